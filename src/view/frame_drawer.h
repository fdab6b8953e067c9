// One frame of the window: the panel built (when shown) and drawn over an image, presented, and
// the rate of presents.
#pragma once

#include <cstdint>
#include <vector>

#include "base/image.h"
#include "view/panel.h"
#include "view/presenter.h"

namespace vmls {

/// Frames per second over the last second of ticks.
class FpsCounter {
public:
    /// A frame was presented now.
    void tick();
    /// Frames per second over the ticks of the last second; 0 before two ticks.
    double fps() const;

private:
    std::vector<double> m_times;  // ms
};

/// Presents the frames of the loops, with the panel when it is shown.
class FrameDrawer {
public:
    FrameDrawer(Presenter& presenter, Panel& panel) : m_presenter(presenter), m_panel(panel) {}

    /// Presents `image` with the panel over it when `panel`; with `capture`, reads the window's
    /// frame back (Presenter::present). Returns what the panel asked for.
    PanelActions present(const Image& image, const FrameInfo& info, bool panel,
                         std::vector<uint8_t>* capture = nullptr);
    /// Frames presented per second, recently.
    double fps() const { return m_fps.fps(); }

private:
    Presenter& m_presenter;
    Panel& m_panel;
    FpsCounter m_fps;
};

}  // namespace vmls
