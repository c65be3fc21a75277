#pragma once
// Which two objects go together, and how: proposals of a goal (spec
// planning-model.md section 3: objects a, b and T_rel) from the objects'
// outlines alone, ranked by a score. Doubles at this boundary; the exact
// check of each mate (interiors disjoint) is inside (CGAL in the .cpp only).
//
// Two kinds of proposal:
// - `mate` (overlap false): complementary boundary matching. Candidate poses
//   come from pairs of straight boundary pieces of equal length (after
//   merging nearly collinear edges), one of each object, laid against each
//   other with opposite directions; each is scored on boundary samples
//   (contact within `contact_tolerance` with opposed normals, penetration
//   deeper than it), the best refined by point-to-line ICP and verified
//   exactly: the exact area of a ∩ T_rel(b) within `max_overlap_area`, then b
//   backed off along the contact normal until the interiors are disjoint.
//   Score = 1 + the mated contact length [mm], each straight piece's contact
//   weighted by the share of the piece it covers on both objects, times a joint
//   factor from the smoothness of the worst end of the contact (1 when the two
//   outlines leaving it continue each other straight, as the halves of a broken
//   edge do; down to 0.1 from 20 degrees off).
// - `insertion_guess` (overlap true, a pen into a cap): a top view shows no
//   mating contour, so this is a guess from widths: both objects elongated,
//   the narrower end of b fits a's end (width ratio within
//   [min_width_ratio, max_width_ratio]), axes aligned, b inside a by
//   `insert_depth_fraction` of a's length. Score in (0, 1]: always below any mate.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "jig/core/scene.hpp"
#include "jig/core/types.hpp"

namespace jig::pair {

enum class ProposalKind { mate, insertion_guess };
const char* to_string(ProposalKind kind);  // "mate", "insertion_guess"

struct PairOptions {
  std::size_t top = 5;                 // proposals returned (best first)
  double sample_spacing = 0.5;         // [mm] boundary samples for scoring
  double contact_tolerance = 0.25;     // [mm] a sample within this of the other boundary touches it
  double normal_tolerance = 0.35;      // [rad] opposed normals within this angle count as contact
  double merge_tolerance = 0.1;        // [mm] edges merged into one straight piece when within this of its chord
  double min_piece_length = 2.0;       // [mm] shorter straight pieces propose no pose
  double min_partial_length = 5.0;     // [mm] pieces of unequal length propose poses (ends aligned) from this length
  double length_tolerance = 0.02;      // relative, plus contact_tolerance: "equal length" pieces
  double min_contact = 2.0;            // [mm] a mate needs at least this contact, weighted by coverage and joints
  double max_overlap_area = 0.05;      // [mm^2] per mm of contact: exact area of a ∩ T_rel(b) allowed
  double min_elongation = 1.5;         // insertion guess: length / width of both objects
  double min_width_ratio = 0.45;       // insertion guess: b's end width / a's end width
  double max_width_ratio = 0.95;
  double insert_depth_fraction = 0.4;  // insertion guess: depth of b in a, share of a's length
  bool insertion_guesses = true;       // propose them at all
  double time_limit_s = 60;            // [s] matching stops here (stats.timed_out), proposals from what was searched
};

// At most this many straight pieces per object (the longest) propose poses.
inline constexpr std::size_t kMaxPiecesPerObject = 400;

struct Proposal {
  std::string a;          // id of object a (the one T_rel is relative to)
  std::string b;          // id of object b
  Pose2d relative;        // T_rel: b's assembled placement = T_a ∘ T_rel (spec section 3)
  ProposalKind kind = ProposalKind::mate;
  bool overlap = false;   // goal.overlap: false for a mate, true for an insertion guess
  double score = 0.0;     // ranking score (mate: weighted contact [mm]; guess: (0, 1])
  double contact = 0.0;   // [mm] boundary length in contact (mate), 0 for a guess
  double overlap_area = 0.0;  // [mm^2] exact area of a ∩ T_rel(b) (mate), 0 for a guess
  std::string note;       // one line: how it was found ("guess: ..." for a guess)
};

struct PairStats {
  std::size_t objects = 0, vertices = 0;
  std::size_t pieces = 0;       // straight boundary pieces long enough to propose poses
  std::size_t hypotheses = 0;   // candidate poses scored on samples
  std::size_t verified = 0;     // candidate poses checked exactly
  bool timed_out = false;       // the time limit stopped the matching before every object pair was searched
  double time_ms = 0.0;
};

struct PairResult {
  std::vector<Proposal> proposals;  // best first, at most options.top
  PairStats stats;
};

// Proposals for the objects (each a simple CCW polygon [mm], ids distinct).
// Fewer than two objects give no proposals. Throws InputError for bad options
// (non-positive spacing, tolerances or time limit, top == 0), naming the value.
PairResult propose(const std::vector<Body>& objects, const PairOptions& options = {});

// The scene with a support to pair around: unchanged when it names a support or
// has fixed bodies (and no `support_id`); else `support_id`, or with none the
// largest-area object (the jig is the biggest thing on the table), is made
// fixed and named the support, so that pairs are sought among the other
// objects. Throws InputError when `support_id` is no body of the scene, or
// when the scene has neither fixed bodies nor three objects.
Scene choose_support(const Scene& scene, const std::optional<std::string>& support_id = std::nullopt);

// The scene with `p` as its goal (relative given; point pairs dropped; the
// support and everything else kept). Precondition: p.a, p.b are objects of it.
Scene with_goal(const Scene& scene, const Proposal& p);

// Reads a scene that may lack a goal (jig-scene/1 otherwise: every other field
// checked as read_scene does). `-` reads stdin. Throws InputError.
Scene read_scene_for_pairing(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace jig::pair
