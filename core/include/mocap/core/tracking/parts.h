// Body parts from blobs (paper §3.3): the face, the two forearm-and-hand blobs, the golden belt
// and, for the full body, the two feet. Each part is followed from frame to frame: blobs are
// matched to each part's predicted ellipse; a blob two parts claim is a merge and its cells are
// split between them by distance to their predicted ellipses; further blobs inside a part's
// ellipse are pieces of it (re-united); a part with no blob is predicted and flagged, and lost
// after a while, then found again from where parts are on the body. Depth evidence comes out of
// the same bookkeeping: who stays whole where two parts overlap, and who vanishes into the
// costume.
#pragma once

#include <array>
#include <cstdint>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/tracking/blobs.h"
#include "mocap/core/tracking/cell_masks.h"

namespace mocap::tracking {

enum class Part : std::uint8_t { head, left_hand, right_hand, belt, left_foot, right_foot };
inline constexpr int kPartCount = 6;
constexpr std::size_t index(Part p) { return static_cast<std::size_t>(p); }
const char* part_name(Part p);

enum class PartStatus : std::uint8_t {
  found,      // seen this frame (alone, re-united from pieces, or split from a merge)
  predicted,  // not seen: moved on by its last velocity; confidence falls
  lost,       // not seen for too long (or never yet): position unknown
};

struct PartState {
  PartStatus status = PartStatus::lost;
  Ellipse ellipse;                                    // last seen or predicted, px
  Eigen::Vector2f velocity{0, 0};                     // px per frame
  float area_ref = 0;                                 // usual visible area when seen whole, px
  Eigen::Matrix2f cov_ref = Eigen::Matrix2f::Zero();  // usual shape when seen whole, px^2
  float area_seen = 0;                                // this frame, px (0 if not seen)
  int missing = 0;                                    // frames since last seen
  float confidence = 0;                               // [0, 1]
  bool merged = false;  // this frame's cells were split from a shared blob
};

struct PartOptions {
  BodyKind body = BodyKind::upper;
  int min_blob_cells = 12;             // smaller blobs are noise (a cell is 2x2 px)
  float motion_px = 14.0f;             // allowance beyond the predicted ellipse when matching
  float gate = 3.0f;                   // match gate, Mahalanobis
  float max_speed_px = 30.0f;          // a part's velocity is capped at this, px per frame
  int max_predicted_frames = 12;       // then a hand or foot is lost
  int max_predicted_body_frames = 90;  // the face and belt rarely vanish for long: hold them
  float head_max_aspect = 3.5f;        // major/minor spread ratio of a face when found anew
  // A part is found anew from a blob of at least 3 x min_blob_cells cells at once, or from a
  // smaller one (above the noise floor) that has stayed in place for this many frames in a row:
  // small parts (feet) straddle the size limit, and a colour shift of a grey level or two moves
  // their blobs across it.
  int confirm_frames = 2;
};

// Per-frame bookkeeping; fixed memory.
class PartTracker {
 public:
  explicit PartTracker(const PartOptions& options);

  // One frame: skin and gold blobs of the cleaned masks. `torso_quad`: the torso's outline in
  // the previous frame (shoulders, hips; px), for the costume cues. Writes cues to `evidence`.
  void update(const BlobLabeller& skin, const BlobLabeller& gold,
              const std::array<Eigen::Vector2f, 4>* torso_quad, ImageEvidence& evidence);
  const PartState& part(Part p) const { return parts_[index(p)]; }
  // Every part of the body seen this frame.
  bool all_found() const;
  const PartOptions& options() const { return options_; }

 private:
  void match_skin(const BlobLabeller& skin);
  void find_lost_skin(const BlobLabeller& skin, const std::array<bool, 64>& used);
  void track_belt(const BlobLabeller& gold);
  void finish(Part p, const Moments* m, bool merged);
  // Follows this frame's unclaimed blobs from the last frame's (same place: within motion_px)
  // and marks in `confirmed` those held for confirm_frames frames.
  void follow_unclaimed(const BlobLabeller& skin, const std::array<bool, 64>& used,
                        std::array<bool, 64>& confirmed);
  void add_cues(const std::array<Eigen::Vector2f, 4>* torso_quad, ImageEvidence& evidence);

  PartOptions options_;
  std::array<PartState, kPartCount> parts_{};
  std::array<Moments, kPartCount> seen_{};
  std::array<bool, kPartCount> has_seen_{};
  std::array<std::int8_t, kPartCount> merged_with_{};
  std::array<std::int16_t, kPartCount> split_blob_{};  // the shared blob a merged part came from
  float torso_ref_ = 0;                                // usual face-to-belt distance, px
  // Unclaimed blobs of the last frame and for how many frames each has been in place. Bounded on
  // purpose: blobs come largest first, so only the smallest (noise) go unremembered.
  struct Unclaimed {
    Eigen::Vector2f centre{0, 0};
    int frames = 0;
  };
  static constexpr int kMaxUnclaimed = 16;
  std::array<Unclaimed, kMaxUnclaimed> unclaimed_{};
  int unclaimed_count_ = 0;
};

// Body-model link that a part's depth stands for in cues (forearm for a hand blob).
int part_link(Part p);

}  // namespace mocap::tracking
