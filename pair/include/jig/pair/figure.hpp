#pragma once
// Pictures of pairing proposals: the objects as found, then one panel per
// proposal with a in place and b at its proposed assembled pose T_rel.
#include <cstddef>
#include <string>
#include <vector>

#include "jig/core/scene.hpp"
#include "jig/draw/canvas.hpp"
#include "jig/pair/pair.hpp"

namespace jig::pair {

// `title` goes above the first panel. At most `max_panels` proposals are drawn.
draw::Canvas pair_figure(const std::vector<Body>& objects, const std::vector<Proposal>& proposals,
                         const std::string& title = "", std::size_t max_panels = 3);

}  // namespace jig::pair
