#pragma once
/// \file OpenMP scheduling constants shared by the loops of the step.

namespace dem {

/// Loops are scheduled statically: each thread gets the same contiguous range of bodies (and
/// of their spheres) in every phase of every step, so their data stays in that core's cache.
/// Dynamic chunks of 256 balanced the dense bottom against the loose top, but moved every
/// body to a random core each phase: the second thread bought 1.36x on B1, static buys 2.2x
/// (bench/README.md, closing note of this change). On a machine whose other processes take a core,
/// a static loop waits for its slowest thread: run with --threads 1 there. Which thread runs an
/// item never changes the results (each item writes only its own outputs). Below this many items a
/// loop runs serially: a parallel region costs microseconds, more than the work of a few hundred
/// bodies.
[[maybe_unused]] inline constexpr long kParallelMin = 512;  // unused without OpenMP

}  // namespace dem
