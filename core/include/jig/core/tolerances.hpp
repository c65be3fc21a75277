#pragma once
// The named tolerances of spec planning-model.md, one home for all of them.
// The planner, the checker and the bench reference read these; none of them
// keeps a literal of its own.
namespace jig {

// Lengths: positions, distances, openings, the finger-disk margin, how close a
// point must be to a vertex to take the vertex rule (sections 4, 5) [mm].
inline constexpr double kSpecLengthTolerance = 1e-6;
// Areas: an intersection or swept overlap below this is no overlap (section 5) [mm^2].
inline constexpr double kSpecAreaTolerance = 1e-6;
// Angles: the rotation part of a pose compared in the checker [rad].
inline constexpr double kSpecAngleTolerance = 1e-9;
// A unit direction in a plan file is unit within this (section 7) [1].
inline constexpr double kUnitDirectionTolerance = 1e-6;
// How deep a grazing slide may sweep over a body it passes, kept far inside
// kSpecLengthTolerance so that rounding the plan to doubles cannot push it out
// (planner and bench reference) [mm].
inline constexpr double kGrazeDepth = 1e-9;

}  // namespace jig
