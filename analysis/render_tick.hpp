#pragma once

/// @file
/// One picture on demand (`pccbf render BAG --at T`, issue 12): replays the bag
/// from the window's start up to bag time T and draws the last planner tick at
/// or before T, as the whole panel or one of its views
/// (render/panel_layout.hpp, CutView), into a PNG for a bug report. The picture
/// is the frame `pccbf replay --frames` writes for that tick, or the part of
/// it.

#include <cstdint>
#include <string>

#include "analysis/parameters.hpp"
#include "analysis/replay_run.hpp"
#include "render/panel_layout.hpp"

namespace pccbf::analysis {

struct RenderTickRequest {
  ReplayRequest replay;  ///< The bag, topics and window start; out_dir and
                         ///< duration are ignored.
  double at_s = 0.0;     ///< T: seconds after the bag's first message, > replay.start_s.
  render::PanelView view = render::PanelView::kPanel;
  std::string out_path;  ///< The PNG to write (atomically).
};

struct RenderTickResult {
  TimeNs tick_time_ns = 0;  ///< Bag time of the drawn tick.
  std::uint64_t tick = 0;   ///< Its index (its frame is frames/NNNNNN.png of a replay).
  int width_px = 0;
  int height_px = 0;
  ReplaySummary replay;  ///< The replay up to T.
};

/// @throws pccbf::Error (kConfig) when T is not after the window's start;
/// (kInput) as RunReplay
///   does, when no planner tick came by T (naming T), or the PNG cannot be
///   written.
RenderTickResult RenderTickAt(const RenderTickRequest& request, const Parameters& parameters, const ReplayHooks& hooks);

}  // namespace pccbf::analysis
