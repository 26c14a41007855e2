#include "goalbench/learner/critic_view.hpp"

#include "goalbench/learner/serialize.hpp"

namespace goalbench::learner {
namespace {

// Replaces `network` by the one saved next, which must have its layer sizes.
void load_shaped(ByteReader& in, Mlp<float>& network, const char* what) {
  Mlp<float> loaded = Mlp<float>::load(in);
  if (loaded.sizes() != network.sizes()) in.fail(std::string(what) + " of other layer sizes");
  network = std::move(loaded);
}

}  // namespace

void CriticSnapshot::save(ByteWriter& out) const {
  q1.save(out);
  q2.save(out);
}

void CriticSnapshot::load(ByteReader& in) {
  load_shaped(in, q1, "a critic snapshot");
  load_shaped(in, q2, "a critic snapshot");
}

void OwnedCritic::save(ByteWriter& out) const {
  q.save(out);
  q_target.save(out);
  optimizer.save(out);
  observation_normalizer.save(out);
  goal_normalizer.save(out);
}

void OwnedCritic::load(ByteReader& in) {
  load_shaped(in, q, "a critic");
  load_shaped(in, q_target, "a critic");
  optimizer.load(in);
  observation_normalizer.load(in);
  goal_normalizer.load(in);
}

}  // namespace goalbench::learner
