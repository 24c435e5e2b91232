// Body parts labelled from the blobs (see parts.h).
#include "mocap/core/tracking/parts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace mocap::tracking {
namespace {

constexpr int kMaxBlobsSeen = 64;
constexpr float kInf = std::numeric_limits<float>::infinity();

float mahalanobis2(const Eigen::Vector2f& d, const Eigen::Matrix2f& cov) {
  return d.dot(cov.inverse() * d);
}

float aspect(const Ellipse& e) { return std::sqrt(e.major / e.minor); }

bool inside(const std::array<Eigen::Vector2f, 4>& q, const Eigen::Vector2f& p) {
  // Convex quad, either winding: p is on the same side of all four edges.
  int pos = 0, neg = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2f& a = q[static_cast<std::size_t>(i)];
    const Eigen::Vector2f& b = q[static_cast<std::size_t>((i + 1) % 4)];
    const float c = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    (c >= 0 ? pos : neg)++;
  }
  return pos == 4 || neg == 4;
}

// The blob whose cells include the point (px), or -1: a part predicted onto a blob is in it,
// however far its centre is from the blob's (a hand over the face, a face under a hand).
int blob_under(const BlobLabeller& skin, const Eigen::Vector2f& p, int nblobs) {
  const int x = static_cast<int>(std::floor(p.x() / 2)),
            y = static_cast<int>(std::floor(p.y() / 2));
  for (int r = 0; r < skin.run_count(); ++r) {
    const Run& run = skin.runs()[r];
    if (run.y == y && run.x0 <= x && x <= run.x1) return run.label < nblobs ? run.label : -1;
  }
  return -1;
}

// The part's usual shape (its last one until it has been seen whole).
Eigen::Matrix2f shape(const PartState& s) {
  return s.cov_ref.trace() > 0 ? s.cov_ref : s.ellipse.cov;
}

}  // namespace

const char* part_name(Part p) {
  switch (p) {
    case Part::head: return "head";
    case Part::left_hand: return "left_hand";
    case Part::right_hand: return "right_hand";
    case Part::belt: return "belt";
    case Part::left_foot: return "left_foot";
    case Part::right_foot: return "right_foot";
  }
  return "?";
}

int part_link(Part p) {
  switch (p) {
    case Part::head: return link::head;
    case Part::left_hand: return link::left_forearm;
    case Part::right_hand: return link::right_forearm;
    case Part::belt: return link::torso;
    case Part::left_foot: return link::left_shank;
    case Part::right_foot: return link::right_shank;
  }
  return -1;
}

PartTracker::PartTracker(const PartOptions& options) : options_(options) {}

bool PartTracker::all_found() const {
  const int n = options_.body == BodyKind::full ? kPartCount : 4;
  for (int p = 0; p < n; ++p)
    if (parts_[static_cast<std::size_t>(p)].status != PartStatus::found) return false;
  return true;
}

void PartTracker::track_belt(const BlobLabeller& gold) {
  const PartState& belt = parts_[index(Part::belt)];
  Moments& m = seen_[index(Part::belt)];
  bool& has = has_seen_[index(Part::belt)];
  if (belt.status != PartStatus::lost) {
    const Eigen::Vector2f pc = belt.ellipse.centre + belt.velocity;
    const Eigen::Matrix2f g =
        belt.ellipse.cov + options_.motion_px * options_.motion_px * Eigen::Matrix2f::Identity();
    for (int b = 0; b < gold.blob_count(); ++b) {
      const Ellipse e = ellipse_of(gold.blob(b).moments);
      if (mahalanobis2(e.centre - pc, g) < options_.gate * options_.gate) {
        m.add(gold.blob(b).moments);
        has = true;
      }
    }
  } else if (gold.blob_count() > 0 && gold.blob(0).moments.n >= 2 * options_.min_blob_cells) {
    m = gold.blob(0).moments;
    has = true;
  }
}

void PartTracker::match_skin(const BlobLabeller& skin) {
  const int nparts = options_.body == BodyKind::full ? kPartCount : 3;
  const int nblobs = std::min(skin.blob_count(), kMaxBlobsSeen);
  std::array<int, kPartCount> best{};
  std::array<Eigen::Vector2f, kPartCount> pc{};
  std::array<Eigen::Matrix2f, kPartCount> gate_cov{};
  std::array<int, kMaxBlobsSeen> claims{};
  std::array<bool, 64> used{};
  const Eigen::Matrix2f motion =
      options_.motion_px * options_.motion_px * Eigen::Matrix2f::Identity();
  for (int p = 0; p < nparts; ++p) {
    if (p == index(Part::belt)) continue;
    const auto k = static_cast<std::size_t>(p);
    best[k] = -1;
    const PartState& s = parts_[k];
    if (s.status == PartStatus::lost) continue;
    pc[k] = s.ellipse.centre + s.velocity;
    gate_cov[k] = shape(s) + motion;
    float bd = options_.gate * options_.gate;
    for (int b = 0; b < nblobs; ++b) {
      const Eigen::Vector2f c = ellipse_of(skin.blob(b).moments).centre;
      const float d = mahalanobis2(c - pc[k], gate_cov[k]);
      if (d < bd) bd = d, best[k] = b;
    }
    if (best[k] < 0) best[k] = blob_under(skin, pc[k], nblobs);
    if (best[k] >= 0) ++claims[static_cast<std::size_t>(best[k])];
  }
  // Blobs with one claimant go to it; shared ones are split cell by cell.
  for (int p = 0; p < nparts; ++p) {
    const auto k = static_cast<std::size_t>(p);
    if (p == index(Part::belt) || best[k] < 0) continue;
    const int b = best[k];
    used[static_cast<std::size_t>(b)] = true;
    if (claims[static_cast<std::size_t>(b)] == 1) {
      seen_[k].add(skin.blob(b).moments);
      has_seen_[k] = true;
    }
  }
  for (int b = 0; b < nblobs; ++b) {
    if (claims[static_cast<std::size_t>(b)] < 2) continue;
    std::array<int, kPartCount> who{};
    int n = 0;
    for (int p = 0; p < nparts; ++p)
      if (p != index(Part::belt) && best[static_cast<std::size_t>(p)] == b)
        who[static_cast<std::size_t>(n++)] = p;
    std::array<Eigen::Matrix2f, kPartCount> inv{};
    std::array<Moments, kPartCount> share{};
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(who[static_cast<std::size_t>(i)]);
      inv[static_cast<std::size_t>(i)] =
          (shape(parts_[k]) + 4.0f * Eigen::Matrix2f::Identity()).inverse();
    }
    for (int r = 0; r < skin.run_count(); ++r) {
      const Run& run = skin.runs()[r];
      if (run.label != b) continue;
      for (int x = run.x0; x <= run.x1; ++x) {
        const Eigen::Vector2f px(2.0f * static_cast<float>(x) + 0.5f,
                                 2.0f * static_cast<float>(run.y) + 0.5f);
        int pick = 0;
        float bd = kInf;
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2f d =
              px - pc[static_cast<std::size_t>(who[static_cast<std::size_t>(i)])];
          const float dd = d.dot(inv[static_cast<std::size_t>(i)] * d);
          if (dd < bd) bd = dd, pick = i;
        }
        share[static_cast<std::size_t>(pick)].add_cell(x, run.y);
      }
    }
    // A claimant left with a sliver was not really there (hidden): its cells go to the largest.
    int largest = 0;
    for (int i = 1; i < n; ++i)
      if (share[static_cast<std::size_t>(i)].n > share[static_cast<std::size_t>(largest)].n)
        largest = i;
    int kept = 0;
    std::array<bool, kPartCount> keep{};
    for (int i = 0; i < n; ++i) {
      const PartState& s = parts_[static_cast<std::size_t>(who[static_cast<std::size_t>(i)])];
      keep[static_cast<std::size_t>(i)] =
          i == largest || s.area_ref <= 0 ||
          4.0 * share[static_cast<std::size_t>(i)].n >= 0.3 * s.area_ref;
      if (!keep[static_cast<std::size_t>(i)])
        share[static_cast<std::size_t>(largest)].add(share[static_cast<std::size_t>(i)]);
      kept += keep[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < n; ++i) {
      if (!keep[static_cast<std::size_t>(i)]) continue;
      const auto k = static_cast<std::size_t>(who[static_cast<std::size_t>(i)]);
      seen_[k].add(share[static_cast<std::size_t>(i)]);
      has_seen_[k] = true;
      if (kept > 1)
        for (int j = 0; j < n; ++j)
          if (j != i && keep[static_cast<std::size_t>(j)]) {
            merged_with_[k] = static_cast<std::int8_t>(who[static_cast<std::size_t>(j)]);
            split_blob_[k] = static_cast<std::int16_t>(b);
          }
    }
  }
  // Pieces: an unclaimed blob within a seen part's own ellipse (a broken blob) re-joins it.
  for (int b = 0; b < nblobs; ++b) {
    if (used[static_cast<std::size_t>(b)]) continue;
    const Eigen::Vector2f c = ellipse_of(skin.blob(b).moments).centre;
    int pick = -1;
    float bd = 4.0f;
    for (int p = 0; p < nparts; ++p) {
      const auto k = static_cast<std::size_t>(p);
      if (p == index(Part::belt) || !has_seen_[k]) continue;
      const float d = mahalanobis2(c - pc[k], shape(parts_[k]) * 1.5f + 0.25f * motion);
      // Only a piece: the part with it must stay about its usual size.
      const auto area = static_cast<float>(4 * (seen_[k].n + skin.blob(b).moments.n));
      if (parts_[k].area_ref > 0 && area > 1.4f * parts_[k].area_ref) continue;
      if (d < bd) bd = d, pick = p;
    }
    if (pick >= 0) {
      seen_[static_cast<std::size_t>(pick)].add(skin.blob(b).moments);
      used[static_cast<std::size_t>(b)] = true;
    }
  }
  find_lost_skin(skin, used);
}

void PartTracker::find_lost_skin(const BlobLabeller& skin, const std::array<bool, 64>& used_in) {
  std::array<bool, 64> used = used_in;
  const int nblobs = std::min(skin.blob_count(), kMaxBlobsSeen);
  const PartState& belt = parts_[index(Part::belt)];
  const bool have_belt = belt.status != PartStatus::lost || has_seen_[index(Part::belt)];
  const Eigen::Vector2f waist = has_seen_[index(Part::belt)]
                                    ? ellipse_of(seen_[index(Part::belt)]).centre
                                    : belt.ellipse.centre;
  // Lost parts, and predicted ones not matched this frame (a part that reappears away from its
  // prediction is taken back by where it is on the body).
  // Merged hands too: a hand whose prediction sat on another part while the hand itself moved
  // away is taken back by the blob that is really it.
  const auto lost = [&](Part p) {
    const auto k = index(p);
    const bool hand = p == Part::left_hand || p == Part::right_hand;
    return (parts_[k].status != PartStatus::found && !has_seen_[k]) ||
           (hand && merged_with_[k] >= 0);
  };
  const auto plausible = [&](Part p, int b) {
    const PartState& s = parts_[index(p)];
    const auto area = static_cast<float>(4 * skin.blob(b).moments.n);
    if (s.status == PartStatus::lost || s.area_ref <= 0) return true;
    return area > 0.5f * s.area_ref && area < 1.8f * s.area_ref;
  };
  const auto take = [&](Part p, int b) {
    const auto k = index(p);
    if (merged_with_[k] >= 0) {  // undo the split: the other part gets the whole blob back
      const auto q = static_cast<std::size_t>(merged_with_[k]);
      seen_[q] = skin.blob(split_blob_[k]).moments;
      merged_with_[q] = merged_with_[k] = -1;
    }
    seen_[index(p)] = skin.blob(b).moments;
    has_seen_[index(p)] = true;
    used[static_cast<std::size_t>(b)] = true;
  };
  // A blob is taken for a part found anew when it is clearly more than noise: three times the
  // noise floor at once, or above the floor and held in place for confirm_frames frames. Size
  // alone lost feet (25-55 cells, the one in shade just under the 36-cell limit), and whether
  // one was found hung on a grey level of the video decoder (docs/RELIABILITY.md); a foot is
  // where it was last frame, a speck of noise is not. Only for parts that are lost: one predicted
  // a moment ago comes back through its gate or as a clear blob, not from a small one elsewhere
  // (a shin above the hem, held in place too, took a briefly hidden foot).
  std::array<bool, 64> confirmed{};
  follow_unclaimed(skin, used, confirmed);
  const int min_part = 3 * options_.min_blob_cells;
  const auto big_enough = [&](int b, bool for_lost_parts) {
    return skin.blob(b).moments.n >= min_part ||
           (for_lost_parts && confirmed[static_cast<std::size_t>(b)]);
  };
  const auto is_lost = [&](Part p) { return parts_[index(p)].status == PartStatus::lost; };
  if (lost(Part::head)) {
    int pick = -1;
    for (int b = 0; b < nblobs; ++b) {
      if (used[static_cast<std::size_t>(b)] || !big_enough(b, is_lost(Part::head))) continue;
      const Ellipse e = ellipse_of(skin.blob(b).moments);
      if (aspect(e) > options_.head_max_aspect) continue;
      if (have_belt && e.centre.y() > waist.y() - 20.0f) continue;
      const PartState& h = parts_[index(Part::head)];
      if (h.area_ref > 0 && (e.area_px < 0.5f * h.area_ref || e.area_px > 2.0f * h.area_ref))
        continue;
      if (have_belt && torso_ref_ > 0) {
        const Eigen::Vector2f d = e.centre - waist;
        if (std::abs(d.x()) > 0.6f * torso_ref_ || -d.y() < 0.6f * torso_ref_ ||
            -d.y() > 1.4f * torso_ref_)
          continue;
      }
      if (pick < 0 || skin.blob(b).moments.n > skin.blob(pick).moments.n) pick = b;
    }
    if (pick >= 0) take(Part::head, pick);
  }
  // Torso scale for the leg zone: head to belt.
  const PartState& head = parts_[index(Part::head)];
  const Eigen::Vector2f head_c = has_seen_[index(Part::head)]
                                     ? ellipse_of(seen_[index(Part::head)]).centre
                                     : head.ellipse.centre;
  const bool full = options_.body == BodyKind::full;
  const float torso = have_belt ? std::max(waist.y() - head_c.y(), 40.0f) : 100.0f;
  // Feet are skin too: never taken for hands, whichever body is tracked.
  const auto in_feet_zone = [&](const Ellipse& e) {
    return have_belt && e.centre.y() > waist.y() + 0.8f * torso;
  };
  const auto pair_up = [&](Part left, Part right, bool feet) {
    const bool need_l = lost(left), need_r = lost(right);
    if (!need_l && !need_r) return;
    const bool all_lost = (!need_l || is_lost(left)) && (!need_r || is_lost(right));
    int c[2] = {-1, -1};
    for (int b = 0; b < nblobs; ++b) {
      if (used[static_cast<std::size_t>(b)] || !big_enough(b, all_lost)) continue;
      const Ellipse e = ellipse_of(skin.blob(b).moments);
      if (in_feet_zone(e) != feet) continue;
      // A hand is within an arm's reach of the neck (about 1.3 face-to-belt lengths).
      if (!feet && have_belt && torso_ref_ > 0 &&
          (e.centre - (head_c + 0.3f * (waist - head_c))).norm() > 1.7f * torso_ref_)
        continue;
      if (c[0] < 0)
        c[0] = b;
      else if (c[1] < 0)
        c[1] = b;
    }
    if (c[0] < 0) return;
    if (need_l && !plausible(left, c[0]) && !need_r) return;
    if (need_r && !plausible(right, c[0]) && !need_l) return;
    if (need_l && need_r) {
      if (c[1] < 0) {
        // One candidate: the side of the body it is on.
        const float mid = have_belt ? waist.x() : head_c.x();
        take(ellipse_of(skin.blob(c[0]).moments).centre.x() > mid ? left : right, c[0]);
        return;
      }
      const bool first_is_left = ellipse_of(skin.blob(c[0]).moments).centre.x() >
                                 ellipse_of(skin.blob(c[1]).moments).centre.x();
      take(left, first_is_left ? c[0] : c[1]);
      take(right, first_is_left ? c[1] : c[0]);
    } else {
      take(need_l ? left : right, c[0]);
    }
  };
  pair_up(Part::left_hand, Part::right_hand, false);
  if (full) pair_up(Part::left_foot, Part::right_foot, true);
}

void PartTracker::follow_unclaimed(const BlobLabeller& skin, const std::array<bool, 64>& used,
                                   std::array<bool, 64>& confirmed) {
  const int nblobs = std::min(skin.blob_count(), kMaxBlobsSeen);
  const float near2 = options_.motion_px * options_.motion_px;
  std::array<Unclaimed, kMaxUnclaimed> now{};
  int count = 0;
  for (int b = 0; b < nblobs && count < kMaxUnclaimed; ++b) {
    if (used[static_cast<std::size_t>(b)]) continue;
    Unclaimed u{ellipse_of(skin.blob(b).moments).centre, 1};
    for (int i = 0; i < unclaimed_count_; ++i) {
      const Unclaimed& last = unclaimed_[static_cast<std::size_t>(i)];
      if ((last.centre - u.centre).squaredNorm() < near2)
        u.frames = std::max(u.frames, std::min(last.frames + 1, options_.confirm_frames));
    }
    confirmed[static_cast<std::size_t>(b)] = u.frames >= options_.confirm_frames;
    now[static_cast<std::size_t>(count++)] = u;
  }
  unclaimed_ = now;
  unclaimed_count_ = count;
}

void PartTracker::finish(Part p, const Moments* m, bool merged) {
  PartState& s = parts_[index(p)];
  s.merged = merged;
  if (m != nullptr && m->n > 0) {
    const Ellipse e = ellipse_of(*m);
    // A merged part's centre is pulled by the split, a sliver's (a part mostly hidden) by what
    // hides it: trust their motion less or not at all.
    const bool sliver = s.area_ref > 0 && e.area_px < 0.35f * s.area_ref;
    const float gain = sliver ? 0.0f : merged ? 0.2f : 0.5f;
    s.velocity =
        s.status == PartStatus::lost
            ? Eigen::Vector2f::Zero()
            : Eigen::Vector2f((1 - gain) * s.velocity + gain * (e.centre - s.ellipse.centre));
    if (sliver) s.velocity *= 0.5f;
    const float speed = s.velocity.norm();
    if (speed > options_.max_speed_px) s.velocity *= options_.max_speed_px / speed;
    s.area_seen = e.area_px;
    if (!merged &&
        (s.area_ref <= 0 || (e.area_px > 0.6f * s.area_ref && e.area_px < 1.6f * s.area_ref))) {
      const bool first = s.area_ref <= 0;
      s.area_ref = first ? e.area_px : 0.9f * s.area_ref + 0.1f * e.area_px;
      // Hands turn and foreshorten: their shape memory follows fast; face and belt slowly.
      const float rate = p == Part::left_hand || p == Part::right_hand ? 0.5f : 0.1f;
      s.cov_ref = first ? e.cov : Eigen::Matrix2f((1 - rate) * s.cov_ref + rate * e.cov);
    }
    s.ellipse = e;
    s.status = PartStatus::found;
    s.missing = 0;
    const float whole = s.area_ref > 0 ? std::min(1.0f, e.area_px / s.area_ref) : 1.0f;
    s.confidence = (merged ? 0.7f : 1.0f) * (0.5f + 0.5f * whole);
    return;
  }
  s.area_seen = 0;
  if (s.status == PartStatus::lost) return;
  ++s.missing;
  s.ellipse.centre += s.velocity;
  s.velocity *= 0.5f;  // a hidden part drifts at most about one frame's motion
  s.confidence *= 0.75f;
  s.status = PartStatus::predicted;
  const bool body_part = p == Part::head || p == Part::belt;
  if (s.missing >
      (body_part ? options_.max_predicted_body_frames : options_.max_predicted_frames)) {
    s.status = PartStatus::lost;
    s.confidence = 0;
    s.velocity.setZero();
  }
}

void PartTracker::update(const BlobLabeller& skin, const BlobLabeller& gold,
                         const std::array<Eigen::Vector2f, 4>* torso_quad,
                         ImageEvidence& evidence) {
  seen_.fill(Moments{});
  has_seen_.fill(false);
  merged_with_.fill(-1);
  split_blob_.fill(-1);
  track_belt(gold);
  match_skin(skin);
  const int n = options_.body == BodyKind::full ? kPartCount : 4;
  for (int p = 0; p < n; ++p) {
    const auto k = static_cast<std::size_t>(p);
    finish(static_cast<Part>(p), has_seen_[k] ? &seen_[k] : nullptr, merged_with_[k] >= 0);
  }
  const PartState& head = parts_[index(Part::head)];
  const PartState& belt = parts_[index(Part::belt)];
  if (head.status == PartStatus::found && belt.status == PartStatus::found && !head.merged) {
    const float t = (head.ellipse.centre - belt.ellipse.centre).norm();
    torso_ref_ = torso_ref_ <= 0 ? t : 0.95f * torso_ref_ + 0.05f * t;
  }
  add_cues(torso_quad, evidence);
}

void PartTracker::add_cues(const std::array<Eigen::Vector2f, 4>* torso_quad,
                           ImageEvidence& evidence) {
  evidence.clear();
  const auto ratio = [&](Part p) {
    const PartState& s = part(p);
    return s.area_ref > 0 ? s.area_seen / s.area_ref : 1.0f;
  };
  const auto cue = [&](Part front, Part back, const Eigen::Vector2f& at, float confidence) {
    OcclusionCue c;
    c.front = static_cast<std::int8_t>(part_link(front));
    c.back = static_cast<std::int8_t>(part_link(back));
    c.at = at;
    c.confidence = std::clamp(confidence, 0.5f, 0.95f);
    evidence.add(c);
  };
  // Two skin parts in one blob: the one that kept its usual area is in front.
  const int n = options_.body == BodyKind::full ? kPartCount : 4;
  for (int p = 0; p < n; ++p) {
    const int q = merged_with_[static_cast<std::size_t>(p)];
    if (q <= p) continue;
    const Part a = static_cast<Part>(p), b = static_cast<Part>(q);
    const float ra = ratio(a), rb = ratio(b);
    if (std::abs(ra - rb) < 0.1f) continue;
    const Eigen::Vector2f at = 0.5f * (part(a).ellipse.centre + part(b).ellipse.centre);
    // Skin on skin: the split follows the predictions, so the areas say little; weak cue.
    const float conf = std::min(0.7f, 0.5f + 0.5f * std::abs(ra - rb));
    if (ra > rb)
      cue(a, b, at, conf);
    else
      cue(b, a, at, conf);
  }
  // A hand that vanished where the face is went behind the head.
  const PartState& face = part(Part::head);
  for (Part h : {Part::left_hand, Part::right_hand}) {
    const PartState& s = part(h);
    if (s.status != PartStatus::predicted || face.status != PartStatus::found) continue;
    if (mahalanobis2(s.ellipse.centre - face.ellipse.centre, shape(face)) < 4.0f)
      cue(Part::head, h, s.ellipse.centre, 0.75f);
  }
  // Hands against the torso: over the belt or the costume.
  const PartState& belt = part(Part::belt);
  for (Part h : {Part::left_hand, Part::right_hand}) {
    const PartState& s = part(h);
    if (s.status == PartStatus::lost) continue;
    const Eigen::Vector2f c = s.ellipse.centre;
    const bool on_belt =
        belt.status == PartStatus::found &&
        mahalanobis2(c - belt.ellipse.centre, belt.ellipse.cov + s.ellipse.cov) < 1.0f;
    const float rh = ratio(h), rb = ratio(Part::belt);
    if (on_belt && s.status == PartStatus::found && rh > 0.8f && rb < 0.9f) {
      cue(h, Part::belt, c, 0.5f + (1.0f - rb) + 0.2f);
      continue;
    }
    if (on_belt && rh < 0.6f && rb > 0.9f) {
      cue(Part::belt, h, c, 0.8f);
      continue;
    }
    if (torso_quad == nullptr || !inside(*torso_quad, c)) continue;
    if (s.status == PartStatus::predicted)
      cue(Part::belt, h, c, 0.8f);
    else if (rh > 0.75f && !s.merged)
      cue(h, Part::belt, c, 0.75f);
    else if (rh < 0.5f)
      cue(Part::belt, h, c, 0.65f);
  }
}

}  // namespace mocap::tracking
