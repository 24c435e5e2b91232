// The learned pose prior: per-link direction histograms in parent frames, its file format and
// its training.
#include "mocap/core/pose_prior.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "joint_at.h"
#include "mocap/core/body_frame.h"

namespace mocap {
namespace {

using Vec3 = Eigen::Vector3f;

static_assert(std::endian::native == std::endian::little,
              "the prior file is little-endian and read by memcpy");

bool nonzero(const Vec3& v) { return v.squaredNorm() > 1e-12f; }

Vec3 link_vector(const Joints3& p, int l) {
  return at(p, kLinks[l].child) - at(p, kLinks[l].parent);
}

constexpr std::uint16_t bits(std::initializer_list<int> links) {
  unsigned m = 0;
  for (int l : links) m |= 1U << l;
  return static_cast<std::uint16_t>(m);
}
constexpr std::uint16_t kTrunk = bits({link::torso, link::left_clavicle, link::right_clavicle});
constexpr std::uint16_t kPelvis = bits({link::torso, link::left_pelvis, link::right_pelvis});

// The von Mises-Fisher density on the unit sphere (per steradian) is
// vmf_norm(kappa) exp(kappa (x.mu - 1)).
double vmf_norm(double kappa) {
  return kappa / (2.0 * std::numbers::pi * (1.0 - std::exp(-2.0 * kappa)));
}

// --- The file format --------------------------------------------------------------------------
constexpr char kMagic[8] = {'M', 'O', 'C', 'P', 'R', 'I', 'O', 'R'};
constexpr std::size_t kHeaderBytes = 8 + 4 * 4;  // magic, version, face bins, terms, reserved
constexpr int kMaxFaceBins = 64;
// Stored values are -log densities: the floor bounds them above; a density cannot exceed the
// kernel's peak, which bounds them below. Anything outside this is corruption.
constexpr float kMinValue = -20.0f, kMaxValue = 40.0f;

std::uint64_t fnv1a(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ULL;
  return h;
}

template <typename T>
T read_le(std::span<const std::uint8_t> bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}
template <typename T>
void append_le(std::vector<std::uint8_t>& out, T v) {
  const std::size_t at_end = out.size();
  out.resize(at_end + sizeof(T));
  std::memcpy(out.data() + at_end, &v, sizeof(T));
}

// The mirror image of a pose: left and right swapped, x negated (a reflection of the world, so
// the result is again a right-handed person).
Joints3 mirrored(const Joints3& p) {
  Joints3 m = p;
  const auto swap = [&](Joint a, Joint b) { std::swap(m[index(a)], m[index(b)]); };
  swap(Joint::left_shoulder, Joint::right_shoulder);
  swap(Joint::left_elbow, Joint::right_elbow);
  swap(Joint::left_wrist, Joint::right_wrist);
  swap(Joint::left_hip, Joint::right_hip);
  swap(Joint::left_knee, Joint::right_knee);
  swap(Joint::left_ankle, Joint::right_ankle);
  for (Vec3& v : m) v.x() = -v.x();
  return m;
}

}  // namespace

std::uint16_t prior_term_links(int term) {
  using namespace link;
  switch (term) {
    case head: return kTrunk | bits({head});
    case left_clavicle:
    case right_clavicle:
    case torso: return kTrunk;
    case left_upper_arm: return kTrunk | bits({left_upper_arm});
    case left_forearm: return kTrunk | bits({left_upper_arm, left_forearm});
    case right_upper_arm: return kTrunk | bits({right_upper_arm});
    case right_forearm: return kTrunk | bits({right_upper_arm, right_forearm});
    case left_pelvis: return kTrunk | bits({left_pelvis});
    case right_pelvis: return kTrunk | bits({right_pelvis});
    case left_thigh: return kPelvis | bits({left_thigh});
    case right_thigh: return kPelvis | bits({right_thigh});
    case left_shank: return kPelvis | bits({left_thigh, left_shank});
    case right_shank: return kPelvis | bits({right_thigh, right_shank});
    default: return 0;
  }
}

bool prior_term_direction(const Joints3& p, BodyKind body, int term, Vec3& out) {
  using namespace link;
  if (term < 0 || term >= link_count(body)) return false;
  const Vec3 up = at(p, Joint::neck) - at(p, Joint::waist);
  const bool legs =
      term == left_thigh || term == right_thigh || term == left_shank || term == right_shank;
  BodyFrame f;
  if (legs ? !make_body_frame(at(p, Joint::left_hip) - at(p, Joint::right_hip), up, f)
           : !make_body_frame(at(p, Joint::left_shoulder) - at(p, Joint::right_shoulder), up, f))
    return false;
  switch (term) {
    case torso: out = f.local(Vec3::UnitY()); return true;  // the lean: world up in T
    case left_forearm:
    case right_forearm:
    case left_shank:
    case right_shank:  // in the parent limb's carried frame
      return carried(f, link_vector(p, link_to(kLinks[term].parent)), link_vector(p, term), out);
    default: {
      const Vec3 v = link_vector(p, term);
      if (!nonzero(v)) return false;
      out = f.local(v);
      return true;
    }
  }
}

PriorDirections prior_directions(const Joints3& p, BodyKind body) {
  PriorDirections d;
  for (int t = 0; t < link_count(body); ++t)
    if (prior_term_direction(p, body, t, d.dir[static_cast<std::size_t>(t)]))
      d.valid = static_cast<std::uint16_t>(d.valid | 1U << t);
  return d;
}

// --- Cube map --------------------------------------------------------------------------------

int CubeMap::bin(const Vec3& d) const {
  const float ax = std::abs(d.x()), ay = std::abs(d.y()), az = std::abs(d.z());
  int axis;
  float m, a, b;
  if (ax >= ay && ax >= az) {
    axis = 0, m = d.x(), a = d.y(), b = d.z();
  } else if (ay >= az) {
    axis = 1, m = d.y(), a = d.z(), b = d.x();
  } else {
    axis = 2, m = d.z(), a = d.x(), b = d.y();
  }
  if (!(std::abs(m) > 0.0f)) return 0;  // zero or NaN: callers pass valid directions only
  const float scale = 0.5f * static_cast<float>(n) / std::abs(m);
  const int i = std::clamp(static_cast<int>((a + std::abs(m)) * scale), 0, n - 1);
  const int j = std::clamp(static_cast<int>((b + std::abs(m)) * scale), 0, n - 1);
  return ((2 * axis + (m < 0.0f ? 1 : 0)) * n + i) * n + j;
}

Vec3 CubeMap::centre(int bin) const {
  const int face = bin / (n * n);
  const int i = bin / n % n;
  const int j = bin % n;
  const float a = (2.0f * static_cast<float>(i) + 1.0f) / static_cast<float>(n) - 1.0f;
  const float b = (2.0f * static_cast<float>(j) + 1.0f) / static_cast<float>(n) - 1.0f;
  const float m = face % 2 ? -1.0f : 1.0f;
  Vec3 v;
  switch (face / 2) {
    case 0: v = {m, a, b}; break;
    case 1: v = {b, m, a}; break;
    default: v = {a, b, m}; break;
  }
  return v.normalized();
}

// --- PosePrior ---------------------------------------------------------------------------------

PosePrior::PosePrior(CubeMap cube, std::vector<float> table)
    : cube_(cube), table_(std::move(table)) {}

std::array<float, kPriorTerms> PosePrior::term_costs(const Joints3& pose, BodyKind body) const {
  std::array<float, kPriorTerms> out{};
  const PriorDirections d = prior_directions(pose, body);
  const int terms = link_count(body);
  for (int t = 0; t < terms; ++t)
    out[static_cast<std::size_t>(t)] =
        (d.valid >> t & 1U) ? term_cost(t, d.dir[static_cast<std::size_t>(t)]) : kUnknownCost;
  return out;
}

float PosePrior::cost(const Joints3& pose, BodyKind body) const {
  const PriorDirections d = prior_directions(pose, body);
  const int terms = link_count(body);
  float sum = 0;
  for (int t = 0; t < terms; ++t)
    sum += (d.valid >> t & 1U) ? term_cost(t, d.dir[static_cast<std::size_t>(t)]) : kUnknownCost;
  return sum;
}

namespace {
const std::array<std::uint16_t, kPriorTerms>& all_term_links() {
  static const std::array<std::uint16_t, kPriorTerms> links = [] {
    std::array<std::uint16_t, kPriorTerms> a{};
    for (int t = 0; t < kPriorTerms; ++t) a[static_cast<std::size_t>(t)] = prior_term_links(t);
    return a;
  }();
  return links;
}
}  // namespace

PosePriorCost::PosePriorCost(const PosePrior& prior, BodyKind body, float weight)
    : prior_(&prior),
      body_(body),
      weight_(weight),
      tables_(std::span(all_term_links()).first(static_cast<std::size_t>(link_count(body))), body) {
}

void PosePriorCost::fill(const FrameGeometry& g) const {
  tables_.fill(g, [&](int term, const Joints3& p) {
    Vec3 dir;
    return prior_term_direction(p, body_, term, dir) ? prior_->term_cost(term, dir)
                                                     : PosePrior::kUnknownCost;
  });
}

void PosePriorCost::prepare(const FrameGeometry& g) const {
  if (!tables_.holds(g)) fill(g);
}

float PosePriorCost::cost(const Joints3& pose, const FrameGeometry& g) const {
  FlipMask mask = 0;
  if (!tables_.lookup(pose, mask)) {
    if (tables_.holds(g)) return weight_ * prior_->cost(pose, body_);  // not a pose of this frame
    fill(g);
    if (!tables_.lookup(pose, mask)) return weight_ * prior_->cost(pose, body_);
  }
  return weight_ * tables_.sum(mask);
}

std::vector<std::uint8_t> PosePrior::serialize() const {
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  append_le<std::uint32_t>(out, kFormatVersion);
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(cube_.n));
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(kPriorTerms));
  append_le<std::uint32_t>(out, 0);
  for (float v : table_) append_le<float>(out, v);
  append_le<std::uint64_t>(out, fnv1a(out));
  return out;
}

Result<PosePrior> PosePrior::parse(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes + 8)
    return Error{"pose prior: truncated (" + std::to_string(bytes.size()) +
                 " bytes, shorter than the header)"};
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return Error{"pose prior: not a pose prior file (bad magic; expected \"MOCPRIOR\")"};
  const auto version = read_le<std::uint32_t>(bytes, 8);
  if (version != kFormatVersion)
    return Error{"pose prior: format version " + std::to_string(version) + ", this build reads " +
                 std::to_string(kFormatVersion) + " (regenerate it with scripts/train-prior)"};
  const auto n = read_le<std::uint32_t>(bytes, 12);
  const auto terms = read_le<std::uint32_t>(bytes, 16);
  if (n < 1 || n > kMaxFaceBins)
    return Error{"pose prior: wrong shape: " + std::to_string(n) +
                 " bins per cube face side (expected 1-" + std::to_string(kMaxFaceBins) + ")"};
  if (terms != kPriorTerms)
    return Error{"pose prior: wrong shape: " + std::to_string(terms) + " terms (expected " +
                 std::to_string(kPriorTerms) + ")"};
  // Reserved for a later version: zero, so that a file the writer did not make is not taken as one
  // (found by fuzz/pose_prior_fuzz.cc: such a file parsed and serialized to different bytes).
  const auto reserved = read_le<std::uint32_t>(bytes, 20);
  if (reserved != 0)
    return Error{"pose prior: corrupt header (reserved field is " + std::to_string(reserved) +
                 ", expected 0)"};
  CubeMap cube{static_cast<int>(n)};
  const std::size_t values =
      static_cast<std::size_t>(terms) * static_cast<std::size_t>(cube.bins());
  const std::size_t expected = kHeaderBytes + 4 * values + 8;
  if (bytes.size() < expected)
    return Error{"pose prior: truncated (" + std::to_string(bytes.size()) + " bytes, expected " +
                 std::to_string(expected) + ")"};
  if (bytes.size() > expected)
    return Error{"pose prior: " + std::to_string(bytes.size() - expected) +
                 " unexpected bytes after the table (expected " + std::to_string(expected) + ")"};
  const auto stored = read_le<std::uint64_t>(bytes, expected - 8);
  if (stored != fnv1a(bytes.first(expected - 8)))
    return Error{"pose prior: corrupt (checksum mismatch)"};
  std::vector<float> table(values);
  for (std::size_t i = 0; i < values; ++i) {
    const auto v = read_le<float>(bytes, kHeaderBytes + 4 * i);
    if (!(v >= kMinValue && v <= kMaxValue))
      return Error{"pose prior: value " + std::to_string(i) + " out of range"};
    table[i] = v;
  }
  return PosePrior(cube, std::move(table));
}

// --- Training ----------------------------------------------------------------------------------

PosePriorTrainer::PosePriorTrainer(const PriorTrainOptions& options)
    : options_(options), cube_{std::clamp(options.face_bins, 1, kMaxFaceBins)} {
  counts_.assign(static_cast<std::size_t>(kPriorTerms * cube_.bins()), 0.0);
}

void PosePriorTrainer::add(const Joints3& pose, BodyKind body) {
  const auto count = [&](const Joints3& p) {
    const PriorDirections d = prior_directions(p, body);
    for (int t = 0; t < kPriorTerms; ++t) {
      if (!(d.valid >> t & 1U)) continue;
      counts_[static_cast<std::size_t>(t * cube_.bins() +
                                       cube_.bin(d.dir[static_cast<std::size_t>(t)]))] += 1.0;
      ++samples_[static_cast<std::size_t>(t)];
    }
  };
  count(pose);
  if (options_.mirror) count(mirrored(pose));
}

Result<PosePrior> PosePriorTrainer::build() const {
  if (options_.face_bins < 1 || options_.face_bins > kMaxFaceBins)
    return Error{"prior training: face bins must be 1-" + std::to_string(kMaxFaceBins)};
  if (!(options_.kappa > 0.0f) || !(options_.floor > 0.0f && options_.floor <= 1.0f))
    return Error{"prior training: kappa must be > 0 and the floor in (0, 1]"};
  const int bins = cube_.bins();
  std::vector<Vec3> centres(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) centres[static_cast<std::size_t>(b)] = cube_.centre(b);
  const double kappa = options_.kappa;
  const double norm = vmf_norm(kappa);
  const double uniform = 1.0 / (4.0 * std::numbers::pi);
  std::vector<float> table(static_cast<std::size_t>(kPriorTerms * bins));
  for (int t = 0; t < kPriorTerms; ++t) {
    const auto n = static_cast<double>(samples_[static_cast<std::size_t>(t)]);
    if (n <= 0) return Error{"prior training: no samples for " + link_name(t) + "'s term"};
    const double* c = &counts_[static_cast<std::size_t>(t * bins)];
    for (int b = 0; b < bins; ++b) {
      double density = 0;
      for (int s = 0; s < bins; ++s) {
        if (c[s] == 0.0) continue;
        const double dot =
            centres[static_cast<std::size_t>(b)].dot(centres[static_cast<std::size_t>(s)]);
        density += c[s] * std::exp(kappa * (dot - 1.0));
      }
      density *= norm / n;
      const double p = (1.0 - options_.floor) * density + options_.floor * uniform;
      table[static_cast<std::size_t>(t * bins + b)] = static_cast<float>(-std::log(p));
    }
  }
  return PosePrior(cube_, std::move(table));
}

Result<PosePrior> adapt_prior_to_pose(const PosePrior& prior, const Joints3& pose, BodyKind body,
                                      const PriorAdaptOptions& options) {
  if (!(options.kappa > 0.0f) || !(options.share >= 0.0f && options.share <= 1.0f))
    return Error{"prior adaptation: kappa must be > 0 and the share in [0, 1]"};
  const CubeMap& cube = prior.cube();
  const int bins = cube.bins();
  if (prior.table().size() != static_cast<std::size_t>(kPriorTerms * bins))
    return Error{"prior adaptation: the prior is empty"};
  const double norm = vmf_norm(options.kappa);
  std::vector<float> table = prior.table();
  for (int t = 0; t < link_count(body); ++t) {
    Vec3 mean;
    if (!(options.terms >> t & 1U) || !prior_term_direction(pose, body, t, mean)) continue;
    mean.normalize();
    for (int b = 0; b < bins; ++b) {
      float& v = table[static_cast<std::size_t>(t * bins + b)];
      const double own = norm * std::exp(options.kappa * (mean.dot(cube.centre(b)) - 1.0));
      v = static_cast<float>(-std::log(options.share * own + (1.0 - options.share) * std::exp(-v)));
    }
  }
  return PosePrior(cube, std::move(table));
}

}  // namespace mocap
