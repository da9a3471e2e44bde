#pragma once
/// \file OpenMP scheduling constants shared by the loops of the step.

namespace dem {

/// Loops are scheduled dynamically in chunks of 256 items: contact work varies along the bed
/// (dense bottom, loose top) and a busy machine may stall one thread; which thread runs a
/// chunk never changes the results (each item writes only its own outputs).
/// Below this many items a loop runs serially: a parallel region costs microseconds, more
/// than the work of a few hundred bodies.
[[maybe_unused]] inline constexpr long kParallelMin = 512;  // unused without OpenMP

}  // namespace dem
