#pragma once

/// @file
/// Process-wide allocation settings for frame-by-frame work.

namespace pccbf {

/// Serves image-sized buffers (depth, colour, serialized messages) from the heap instead of
/// fresh mmaps, so that the buffers freed and allocated every frame are reused without page
/// faults (about a fifth of the replay layer's time otherwise). Call once at start-up.
void ReuseLargeBuffers();

}  // namespace pccbf
