// Scripted experts for the Fetch tasks, written against the public observation layout only.
#pragma once

#include "goalbench/tasks/env.hpp"

#include <memory>
#include <string>

namespace goalbench::tasks::fetch {

// Returns null if `id` is not a Fetch task.
std::unique_ptr<Policy> make_fetch_expert(const std::string& id);

}  // namespace goalbench::tasks::fetch
