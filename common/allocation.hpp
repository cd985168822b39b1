#pragma once

/// @file
/// Process-wide allocation settings for frame-by-frame work.

namespace pccbf {

/// Serves image-sized buffers (depth, colour, serialized messages) from the heap instead of
/// fresh mmaps, so that the buffers freed and allocated every frame are reused without page
/// faults (about a fifth of the replay layer's time otherwise), from one malloc arena for every
/// thread, so that buffers one thread allocates and another frees do not make memory grow with
/// a bag's length. Call once at start-up, before any thread starts.
void ReuseLargeBuffers();

}  // namespace pccbf
