// The transfer-function editor's operations, independent of the panel that draws them: control
// points moved, added, removed and recoloured, isosurface peaks added, changed and removed. The
// panel calls these and hands desc() to ViewSession::setTransfer; tests call the same.
#pragma once

#include <cstddef>
#include <optional>

#include "base/transfer_params.h"
#include "core/math.h"

namespace vmls {

class TransferEditor {
public:
    /// `desc` over the scalar `range`; empty points become the default ramp, made explicit.
    TransferEditor(const TransferParams& desc, dvec2 range);

    const TransferParams& desc() const { return m_desc; }
    dvec2 range() const { return m_range; }
    size_t points() const { return m_desc.points.size(); }
    const TransferPoint& point(size_t i) const { return m_desc.points.at(i); }

    /// Moves point i to scalar s and extinction tau: s stays between its neighbours (strictly,
    /// so the order holds) and within the range, tau >= 0.
    void movePoint(size_t i, double s, double tau);
    /// Inserts a point at s (clamped to the range) with the colour and extinction the function
    /// has there, so the function is unchanged until it moves; returns its index.
    size_t addPoint(double s);
    /// Removes point i unless only two are left; returns whether it did.
    bool removePoint(size_t i);
    void setColor(size_t i, const dvec3& color);

    /// Adds an isosurface at `value` (clamped to the range) as a peak of `tau` and `color`, 1% of
    /// the range wide; returns its index.
    size_t addIso(double value, const dvec3& color, double tau);
    void setIso(size_t i, const IsoPeak& iso);
    void removeIso(size_t i);

    /// The nearest point to (s, tau) in the editor's normalized plot (s over the range on x, tau
    /// over tauScale on y), if within `radius` of it there.
    std::optional<size_t> pick(double s, double tau, double tauScale, double radius) const;

private:
    TransferParams m_desc;
    dvec2 m_range;
};

}  // namespace vmls
