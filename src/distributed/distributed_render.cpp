// Data- and image-parallel renders over MPI: the decomposition, each rank's render, ordered
// compositing ("over" front to back) and the gather to rank 0.
#include "distributed/distributed_render.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>

#include "core/error.h"
#include "distributed/brick_volume.h"
#include "distributed/bricked_render.h"
#include "distributed/decomposition.h"
#include "distributed/mpi_session.h"
#include "hull/hull.h"
#include "render/scene_renderer.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"
#include "scene/render_scene.h"
#include "scene/value_ranges.h"

#ifdef VMLS_HAVE_MPI
#include <mpi.h>
#endif

namespace vmls {

Distribute parseDistribute(const std::string& text) {
    if (text == "data") return Distribute::Data;
    if (text == "image") return Distribute::Image;
    fail("--distribute must be \"data\" or \"image\", not \"", text, "\"");
}

Compositing parseCompositing(const std::string& text) {
    if (text == "direct") return Compositing::Direct;
    if (text == "reduce_scatter") return Compositing::ReduceScatter;
    fail("--compositing must be \"direct\" or \"reduce_scatter\", not \"", text, "\"");
}

#ifndef VMLS_HAVE_MPI

Rendering renderDistributed(const Prepared&, const PreintTables&, const CameraBasis&, GpuOptions,
                            const DistributedOptions&, std::shared_ptr<const BrickVolume>,
                            std::shared_ptr<const Decomposition>) {
    fail("this vmls was built without MPI; a distributed render needs it (Debian: libopenmpi-dev)");
}

PartPrepared prepareInParts(Scene, bool, bool) {
    fail("this vmls was built without MPI; a distributed render needs it (Debian: libopenmpi-dev)");
}

PartPrepared prepareByOneReader(Scene, bool, bool) {
    fail("this vmls was built without MPI; a distributed render needs it (Debian: libopenmpi-dev)");
}

#else

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// This rank's part of the image: `place` sets the renderer's rows or brick; no inputs (an empty
/// band or brick): transparent, no evaluations. `volumeBytes`: the volume's device bytes.
Rendering renderPart(const GpuContext& ctx, const RenderInputs* inputs, const PreintTables& tables,
                     const CameraBasis& camera, const std::function<void(SceneRenderer&)>& place,
                     uint64_t& volumeBytes) {
    Rendering r;
    if (!inputs) {
        r.image.pixels.assign(size_t(camera.width) * camera.height, vec4(0.0f));
        r.evaluations.assign(r.image.pixels.size(), 0u);
        return r;
    }
    SceneRenderer renderer(ctx, *inputs, tables);
    place(renderer);
    r = renderer.render(camera);
    checkGpuRendering(ctx, r);
    volumeBytes = renderer.renderer().volumeBytes();
    return r;
}

/// This process's peak resident memory, bytes (Linux reports KiB).
double hostPeakBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) * 1024.0;
}

/// A rank's device: with several suitable ones and none asked for, the one of its local rank.
GpuOptions deviceOfRank(GpuOptions gpu, const MpiSession& mpi) {
    if (gpu.device >= 0) return gpu;
    std::vector<uint32_t> suitable;
    for (const DeviceInfo& d : GpuContext::enumerateDevices())
        if (d.suitable) suitable.push_back(d.index);
    if (suitable.size() > 1) gpu.device = int(suitable[size_t(mpi.localRank()) % suitable.size()]);
    return gpu;
}

/// "over" for MPI_Reduce_scatter_block: inout = in over inout, `in` being the lower rank of the
/// visibility-ordered communicator (the nearer brick); RGBA premultiplied, 4 floats per item.
void overOp(void* in, void* inout, int* len, MPI_Datatype*) {
    const float* f = static_cast<const float*>(in);
    float* b = static_cast<float*>(inout);
    for (int i = 0; i < *len; ++i, f += 4, b += 4) {
        const float t = 1.0f - f[3];
        for (int c = 0; c < 4; ++c) b[c] = f[c] + t * b[c];
    }
}

/// The figures every rank sends to rank 0, as doubles.
struct RankFigures {
    double samples, ghosts, deviceBytes, volumeBytes, hostPeakBytes, evaluations, bricks,
        hullTriangles, continued, renderMs, compositeMs;
    double fallbacks, candidates, neighbours, passes, enteredLength, skippedLength, transparent;
};

/// Bytes in one buffer, written and read back in order: what one rank sends another.
class Packet {
public:
    std::vector<char> bytes;
    template <class T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const char* c = reinterpret_cast<const char*>(&v);
        bytes.insert(bytes.end(), c, c + sizeof(T));
    }
    template <class T>
    void putVector(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        put(uint64_t(v.size()));
        const char* c = reinterpret_cast<const char*>(v.data());
        bytes.insert(bytes.end(), c, c + v.size() * sizeof(T));
    }
    template <class T>
    T get() {
        T v;
        take(&v, sizeof(T));
        return v;
    }
    template <class T>
    std::vector<T> getVector() {
        std::vector<T> v(size_t(get<uint64_t>()));
        take(v.data(), v.size() * sizeof(T));
        return v;
    }

private:
    size_t m_at = 0;
    void take(void* to, size_t n) {
        if (m_at + n > bytes.size()) fail("internal: a packet from the reading rank ends early");
        std::memcpy(to, bytes.data() + m_at, n);
        m_at += n;
    }
};

// MPI counts are ints: large packets go in pieces of 1 GiB.
constexpr size_t kPiece = size_t(1) << 30;

void broadcastPacket(Packet& packet, int root) {
    uint64_t size = packet.bytes.size();
    MPI_Bcast(&size, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
    packet.bytes.resize(size_t(size));
    for (size_t at = 0; at < size; at += kPiece)
        MPI_Bcast(packet.bytes.data() + at, int(std::min(kPiece, size_t(size) - at)), MPI_BYTE,
                  root, MPI_COMM_WORLD);
}

void sendPacket(const Packet& packet, int to) {
    const uint64_t size = packet.bytes.size();
    MPI_Send(&size, 1, MPI_UINT64_T, to, 0, MPI_COMM_WORLD);
    for (size_t at = 0; at < size; at += kPiece)
        MPI_Send(packet.bytes.data() + at, int(std::min(kPiece, size_t(size) - at)), MPI_BYTE, to,
                 0, MPI_COMM_WORLD);
}

Packet receivePacket(int from) {
    Packet packet;
    uint64_t size = 0;
    MPI_Recv(&size, 1, MPI_UINT64_T, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    packet.bytes.resize(size_t(size));
    for (size_t at = 0; at < size; at += kPiece)
        MPI_Recv(packet.bytes.data() + at, int(std::min(kPiece, size_t(size) - at)), MPI_BYTE,
                 from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return packet;
}

/// A grid's geometry and value range (not its samples) into a packet and back.
void putGridGeometry(Packet& out, const RegularGrid& g) {
    out.put(g.dims);
    out.put(g.origin);
    out.put(g.spacing);
    out.put(g.minValue);
    out.put(g.maxValue);
}

void getGridGeometry(Packet& in, RegularGrid& g) {
    g.dims = in.get<glm::uvec3>();
    g.origin = in.get<dvec3>();
    g.spacing = in.get<dvec3>();
    g.minValue = in.get<double>();
    g.maxValue = in.get<double>();
}

/// A point set (positions, values, supports) into a packet and back.
void putPoints(Packet& out, const PointSet& p) {
    out.put(p.unit);
    out.putVector(p.positions);
    out.putVector(p.values);
    out.putVector(p.radii);
    out.putVector(p.metrics);
}

PointSet getPoints(Packet& in) {
    PointSet p;
    p.unit = in.get<double>();
    p.positions = in.getVector<dvec3>();
    p.values = in.getVector<float>();
    p.radii = in.getVector<double>();
    p.metrics = in.getVector<glm::dmat3>();
    return p;
}

/// A brick's samples (no octree) into a packet and back.
void putBrick(Packet& out, const BrickVolume& v) {
    out.put(uint8_t(v.hulled));
    out.put(uint8_t(v.hull != nullptr));
    if (v.hull) {
        out.putVector(v.hull->surface().vertices);
        out.putVector(v.hull->surface().triangles);
    }
    out.put(uint8_t(v.irregular));
    out.put(uint64_t(v.samples));
    out.put(uint64_t(v.ghosts));
    out.put(v.held);
    if (v.irregular) {
        putPoints(out, v.points);
        out.putVector(v.tets.tets);
        out.putVector(v.tets.vertexGradients);
        putPoints(out, v.tetBalls);
    } else {
        putGridGeometry(out, v.grid);
        out.putVector(v.grid.values);
    }
}

BrickVolume getBrick(Packet& in) {
    BrickVolume v;
    v.hulled = in.get<uint8_t>() != 0;
    if (in.get<uint8_t>() != 0) {
        HullSurface part;
        part.vertices = in.getVector<dvec3>();
        part.triangles = in.getVector<glm::uvec3>();
        constexpr double kAll = std::numeric_limits<double>::max();
        v.hull = Hull::part(part, {dvec3(-kAll), dvec3(kAll)});
    }
    v.irregular = in.get<uint8_t>() != 0;
    v.samples = size_t(in.get<uint64_t>());
    v.ghosts = size_t(in.get<uint64_t>());
    v.held = in.get<Box>();
    if (v.irregular) {
        v.points = getPoints(in);
        v.tets.tets = in.getVector<glm::uvec4>();
        v.tets.vertexGradients = in.getVector<vec4>();
        v.tetBalls = getPoints(in);
    } else {
        getGridGeometry(in, v.grid);
        v.grid.values = in.getVector<float>();
    }
    return v;
}

}  // namespace

/// The rays' samples sit at k * step (float, as the shaders place them): the longest table length.
static double sampleStep(const std::vector<double>& lengths, double unit) {
    return double(float(lengths[0]) * float(unit));
}

PartPrepared prepareInParts(Scene scene, bool truth, bool ghosts) {
    const MpiSession& mpi = MpiSession::current();
    PartPrepared out;
    Prepared& p = out.p;
    p = prepareGridGeometry(std::move(scene), truth);
    const Decomposition d = Decomposition::ofGrid(p.grid.dims, p.grid.origin, p.grid.spacing,
                                                  mpi.size());
    const Brick& brick = d.bricks()[size_t(mpi.rank())];
    const double step = sampleStep(tableLengths(p.scene.integration), p.unit());
    glm::uvec3 lo, hi;
    brickSampleBox(p.grid, brick, step * (1.0 + 1e-3), p.scene.reconstruction.support, ghosts, lo,
                   hi);
    RegularGrid part = loadRegularGridBox(p.scene.volume, p.scene.file, lo, hi);
    part.origin += p.scene.volume.translate;
    // The whole grid's value range, and the transfer function's.
    double range[2] = {-part.minValue, part.maxValue};
    MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    p.grid.minValue = part.minValue = -range[0];
    p.grid.maxValue = part.maxValue = range[1];
    p.range = transferRange(p.scene.volume, p.grid.minValue, p.grid.maxValue);
    // Skipping: every rank adds its samples to a builder over the whole grid; the raw ranges
    // merge over ranks (each sample is some rank's), then finish as one process's do.
    const ReconstructionParams& rec = p.scene.reconstruction;
    if (p.scene.integration.skipEmpty && rec.method != Method::Analytic) {
        ValueRangeBuilder builder = gridRangeBuilder(p.grid);
        addGridSamples(builder, part, rec);
        std::vector<vec2>& raw = builder.rawRanges();
        std::vector<float> low(raw.size()), high(raw.size());
        for (size_t i = 0; i < raw.size(); ++i) {
            low[i] = raw[i].x;
            high[i] = raw[i].y;
        }
        MPI_Allreduce(MPI_IN_PLACE, low.data(), int(low.size()), MPI_FLOAT, MPI_MIN, MPI_COMM_WORLD);
        MPI_Allreduce(MPI_IN_PLACE, high.data(), int(high.size()), MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
        for (size_t i = 0; i < raw.size(); ++i) raw[i] = vec2(low[i], high[i]);
        p.ranges = finishGridRanges(builder, p.grid, rec);
    }
    out.brick = std::make_shared<const BrickVolume>(gridBrick(std::move(part), brick));
    return out;
}

PartPrepared prepareByOneReader(Scene scene, bool truth, bool ghosts) {
    const MpiSession& mpi = MpiSession::current();
    const int rank = mpi.rank(), n = mpi.size();
    PartPrepared out;
    Prepared& p = out.p;
    // Rank 0 reads and prepares the whole (the supports need every sample's neighbours), splits
    // it and sends what the others need: the geometry, the ranges, the hull and the split.
    Packet head;
    std::optional<Decomposition> d;
    if (rank == 0) {
        p = prepareScene(std::move(scene), truth);
        const IrregularVolume* irr = p.irregular.get();
        d = irr ? Decomposition::ofPoints(irr->points.positions, irr->box, n)
                : Decomposition::ofGrid(p.grid.dims, p.grid.origin, p.grid.spacing, n);
        head.put(uint8_t(irr != nullptr));
        putGridGeometry(head, p.grid);
        head.put(p.range);
        if (irr) {
            head.put(irr->box);
            head.put(irr->points.unit);
            head.put(rootOctree(*irr).lo);
            head.put(rootOctree(*irr).size);
        }
        head.put(uint8_t(p.ranges != nullptr));
        if (p.ranges) {
            head.put(p.ranges->box);
            head.put(p.ranges->dims);
            head.putVector(p.ranges->ranges);
            head.put(p.ranges->overshoot);
        }
        head.putVector(d->toWords());
    } else {
        p.scene = std::move(scene);
        if (truth) p.scene.integration.scheme = Scheme::Truth;
    }
    broadcastPacket(head, 0);
    if (rank != 0) {
        const bool irregular = head.get<uint8_t>() != 0;
        if (irregular) p.grid = placeholderGrid();
        getGridGeometry(head, p.grid);
        p.range = head.get<dvec2>();
        if (irregular) {
            auto v = std::make_shared<IrregularVolume>();
            v->box = head.get<Box>();
            v->points.unit = head.get<double>();
            v->octree.lo = head.get<dvec3>();
            v->octree.size = head.get<double>();
            p.irregular = std::move(v);
        }
        if (head.get<uint8_t>() != 0) {
            auto ranges = std::make_shared<ValueRangeGrid>();
            ranges->box = head.get<Box>();
            ranges->dims = head.get<glm::uvec3>();
            ranges->ranges = head.getVector<vec2>();
            ranges->overshoot = head.get<double>();
            p.ranges = std::move(ranges);
        }
        d = Decomposition::fromWords(head.getVector<double>());
        resolveCamera(p.scene.camera, p.irregular ? p.irregular->box : p.grid.box());
    }
    head = Packet{};
    // Each rank's brick: its samples and ghosts, one packet per rank; the octree is its own.
    const double step = sampleStep(tableLengths(p.scene.integration), p.unit());
    // A mesh's hull: each brick its part (the triangles reaching it), the whole on no rank but 0.
    auto brickOf = [&](int r) {
        const Brick& b = d->bricks()[size_t(r)];
        BrickVolume v = selectBrickSamples(p, b, step * (1.0 + 1e-3), ghosts);
        if (p.irregular && p.irregular->hull) {
            v.hulled = true;
            v.hull = brickHullPart(p.irregular->hull->surface(),
                                   SpanClip{p.irregular->box, b.own, step, {}});
        }
        return v;
    };
    BrickVolume mine;
    if (rank == 0) {
        for (int r = 1; r < n; ++r) {
            Packet brick;
            putBrick(brick, brickOf(r));
            sendPacket(brick, r);
        }
        mine = brickOf(0);
    } else {
        Packet brick = receivePacket(0);
        mine = getBrick(brick);
    }
    if (p.irregular)
        buildBrickOctree(mine, rootOctree(*p.irregular).lo, rootOctree(*p.irregular).size,
                         p.scene.reconstruction.octreeSubcells);
    out.brick = std::make_shared<const BrickVolume>(std::move(mine));
    out.split = std::make_shared<const Decomposition>(std::move(*d));
    return out;
}

Rendering renderDistributed(const Prepared& p, const PreintTables& tables,
                            const CameraBasis& camera, GpuOptions gpu,
                            const DistributedOptions& options,
                            std::shared_ptr<const BrickVolume> read,
                            std::shared_ptr<const Decomposition> split) {
    const MpiSession& mpi = MpiSession::current();
    const int rank = mpi.rank(), n = mpi.size();
    const size_t pixels = size_t(camera.width) * camera.height;
    // Data-parallel: bricks balanced by samples (a rank count the data cannot split fails here,
    // on every rank alike, before any device work).
    const IrregularVolume* irr = p.irregular.get();
    std::optional<Decomposition> d;
    if (split)
        d = *split;
    else if (options.mode == Distribute::Data)
        d = irr ? Decomposition::ofPoints(irr->points.positions, irr->box, n)
                : Decomposition::ofGrid(p.grid.dims, p.grid.origin, p.grid.spacing, n);
    GpuContext ctx(deviceOfRank(gpu, mpi));
    MPI_Datatype rgba;  // one premultiplied RGBA pixel
    MPI_Type_contiguous(4, MPI_FLOAT, &rgba);
    MPI_Type_commit(&rgba);

    Rendering local;
    double compositeMs = 0.0;
    uint64_t samples = 0, ghosts = 0, volumeBytes = 0, continued = 0, hullTriangles = 0;
    size_t subBricks = 1;
    std::vector<vec4> image;              // rank 0: the composited image
    std::vector<uint32_t> evaluations;    // rank 0: summed over ranks
    if (options.mode == Distribute::Image) {
        // Bands of rows over the whole volume; rank 0 gathers them.
        std::vector<int> counts(static_cast<size_t>(n)), displs(static_cast<size_t>(n));
        for (int r = 0; r < n; ++r) {
            const uint64_t a = uint64_t(camera.height) * uint64_t(r) / uint64_t(n);
            const uint64_t b = uint64_t(camera.height) * uint64_t(r + 1) / uint64_t(n);
            counts[size_t(r)] = int((b - a) * camera.width);
            displs[size_t(r)] = int(a * camera.width);
        }
        const uint32_t first = uint32_t(displs[size_t(rank)]) / camera.width;
        const uint32_t rows = uint32_t(counts[size_t(rank)]) / camera.width;
        samples = p.irregular ? p.irregular->points.size() : p.grid.samples().size();
        const RenderInputs inputs = p.renderInputs();
        if (inputs.volume.hull) hullTriangles = inputs.volume.hull->surface().triangles.size();
        local = renderPart(ctx, rows > 0 ? &inputs : nullptr, tables, camera,
                           [&](SceneRenderer& r) { r.setRows(first, rows); }, volumeBytes);
        // Compositing time starts when every rank has rendered (the wait for the slowest is
        // load imbalance, not compositing).
        MPI_Barrier(MPI_COMM_WORLD);
        const auto t0 = Clock::now();
        if (rank == 0) {
            image.resize(pixels);
            evaluations.resize(pixels);
        }
        const size_t mine = size_t(displs[size_t(rank)]);
        MPI_Gatherv(local.image.pixels.data() + mine, counts[size_t(rank)], rgba, image.data(),
                    counts.data(), displs.data(), rgba, 0, MPI_COMM_WORLD);
        MPI_Gatherv(local.evaluations.data() + mine, counts[size_t(rank)], MPI_UINT32_T,
                    evaluations.data(), counts.data(), displs.data(), MPI_UINT32_T, 0,
                    MPI_COMM_WORLD);
        compositeMs = msSince(t0);
    } else {
        // Each rank renders its own brick's spans of every ray.
        const Brick& brick = d->bricks()[size_t(rank)];
        const double step = sampleStep(tables.lengths, p.unit());
        if (read && sampleStep(tableLengths(p.scene.integration), p.unit()) != step)
            fail("internal: the tables' longest length is not the one the brick was read for");
        std::shared_ptr<const BrickVolume> own =
            read ? read
                 : std::make_shared<const BrickVolume>(
                       makeBrickVolume(p, brick, step * (1.0 + 1e-3), options.ghosts));
        const BrickVolume& v = *own;
        samples = v.samples;
        ghosts = v.ghosts;
        const RenderInputs inputs = v.renderInputs(p);
        if (inputs.volume.hull) hullTriangles = inputs.volume.hull->surface().triangles.size();
        // Visibility order for this eye: the ranks renumbered front to back.
        const std::vector<int> order = d->visibilityOrder(camera.eye);
        int position = 0, rootPosition = 0;
        for (int i = 0; i < n; ++i) {
            if (order[size_t(i)] == rank) position = i;
            if (order[size_t(i)] == 0) rootPosition = i;
        }
        MPI_Comm ordered;
        MPI_Comm_split(MPI_COMM_WORLD, 0, position, &ordered);
        // A hull part: the depth at a ray's entry into this brick's stretch is the sum, over
        // this stretch and those behind it, of leaving minus entering (beyond the last
        // stretch a ray is outside): the total less an exclusive scan in visibility order.
        // Collective, once per view (a continued ray's second render reuses it).
        std::optional<std::vector<int32_t>> depths;
        auto exchangeDepths = [&](const std::vector<int32_t>& own) {
            if (depths) return *depths;
            std::vector<int32_t> total(own.size()), front(own.size(), 0);
            MPI_Allreduce(own.data(), total.data(), int(own.size()), MPI_INT32_T, MPI_SUM,
                          MPI_COMM_WORLD);
            MPI_Exscan(own.data(), front.data(), int(own.size()), MPI_INT32_T, MPI_SUM, ordered);
            if (position == 0) std::fill(front.begin(), front.end(), 0);
            for (size_t i = 0; i < own.size(); ++i) total[i] -= front[i];
            depths = std::move(total);
            return *depths;
        };
        // The brick on this rank's device: in sub-bricks where its arrays exceed one binding.
        std::unique_ptr<BrickChain> chain;
        if (v.empty()) {
            if (v.hulled) exchangeDepths(std::vector<int32_t>(pixels, 0));
            local = renderPart(ctx, nullptr, tables, camera, {}, volumeBytes);
        } else {
            BrickChain::Region region;
            region.inputs = inputs;
            region.grid = v.irregular ? nullptr : &v.grid;
            region.points = v.irregular ? &v.points : nullptr;
            if (!v.tets.tets.empty()) {
                region.tets = &v.tets;
                region.tetBalls = &v.tetBalls;
            }
            region.own = brick;
            if (!v.irregular) {
                // The brick's cells in the indices of its part of the grid.
                const glm::uvec3 partLo(glm::round((v.grid.origin - p.grid.origin) / p.grid.spacing));
                region.own.cellLo -= partLo;
                region.own.cellHi -= partLo;
            }
            region.hullPart = v.hulled;
            region.clip = true;
            chain = std::make_unique<BrickChain>(ctx, p, tables, region, options.brickTexels);
            local = chain->render(camera, {}, {}, exchangeDepths);
            volumeBytes = chain->volumeBytes();
            subBricks = chain->bricks();
        }
        // Compositing time starts when every rank has rendered (the wait for the slowest is
        // load imbalance, not compositing).
        MPI_Barrier(MPI_COMM_WORLD);
        auto t0 = Clock::now();
        MPI_Op over;
        MPI_Op_create(&overOp, 0, &over);
        const float cutoff = float(p.scene.integration.opacityCutoff);
        if (cutoff < 1.0f && n > 1) {
            // Early termination as in one process: the colour in front of this brick (an
            // exclusive scan of "over" in visibility order). A ray already opaque in front
            // contributes nothing; one that reaches the cutoff inside this brick is cast again
            // from that colour, so that it stops at the sample where one process's stops.
            std::vector<vec4> front(pixels, vec4(0.0f));
            MPI_Exscan(local.image.pixels.data(), front.data(), int(pixels), rgba, over, ordered);
            if (position == 0) std::fill(front.begin(), front.end(), vec4(0.0f));
            std::vector<uint8_t> finished(pixels, 1u);
            for (size_t i = 0; i < pixels; ++i) {
                const float a = front[i].a;
                // (With nothing in front the first pass already stopped where one process's
                // ray does.)
                if (a >= cutoff) {
                    local.image.pixels[i] = vec4(0.0f);
                } else if (a > 0.0f && a + (1.0f - a) * local.image.pixels[i].a >= cutoff &&
                           chain) {
                    finished[i] = 0u;
                    ++continued;
                }
            }
            compositeMs += msSince(t0);
            if (continued > 0) {
                const Rendering again = chain->render(camera, front, finished, exchangeDepths);
                // This brick's layer: what, under the colour in front, gives the continued ray.
                for (size_t i = 0; i < pixels; ++i) {
                    if (finished[i]) continue;
                    local.image.pixels[i] = (again.image.pixels[i] - front[i]) / (1.0f - front[i].a);
                    local.evaluations[i] += again.evaluations[i];
                }
                local.stats.mlsEvaluations += again.stats.mlsEvaluations;
                addWork(local.stats, again.stats);
            }
            MPI_Barrier(MPI_COMM_WORLD);
            t0 = Clock::now();
        }
        // Each rank composites one block of pixels (the last ones padded with transparency).
        const size_t block = (pixels + size_t(n) - 1) / size_t(n);
        std::vector<vec4> padded(block * size_t(n), vec4(0.0f));
        std::copy(local.image.pixels.begin(), local.image.pixels.end(), padded.begin());
        std::vector<vec4> mineComposited(block, vec4(0.0f));
        if (options.compositing == Compositing::Direct) {
            // Direct send: block j of every rank goes to rank j, which composes the n layers it
            // receives in visibility order (position order of the ordered communicator).
            std::vector<vec4> layers(block * size_t(n));
            MPI_Alltoall(padded.data(), int(block), rgba, layers.data(), int(block), rgba, ordered);
            for (size_t i = 0; i < block; ++i) {
                vec4 acc(0.0f);
                for (int j = 0; j < n; ++j) acc += (1.0f - acc.a) * layers[size_t(j) * block + i];
                mineComposited[i] = acc;
            }
        } else {
            // MPI_Reduce_scatter_block with a non-commutative "over": the standard fixes the
            // operand order by rank, which the ordered communicator makes the visibility order.
            MPI_Reduce_scatter_block(padded.data(), mineComposited.data(), int(block), rgba, over,
                                     ordered);
        }
        MPI_Op_free(&over);
        std::vector<vec4> gathered(position == rootPosition ? block * size_t(n) : 0);
        MPI_Gather(mineComposited.data(), int(block), rgba, gathered.data(), int(block), rgba,
                   rootPosition, ordered);
        if (rank == 0) {
            gathered.resize(pixels);
            image = std::move(gathered);
            evaluations.resize(pixels);
        }
        MPI_Reduce(local.evaluations.data(), evaluations.data(), int(pixels), MPI_UINT32_T,
                   MPI_SUM, 0, MPI_COMM_WORLD);
        MPI_Comm_free(&ordered);
        compositeMs += msSince(t0);
    }

    MPI_Type_free(&rgba);

    // Every rank's figures to rank 0.
    const RenderStats& s = local.stats;
    const RankFigures mine{double(samples),
                           double(ghosts),
                           double(ctx.peakDeviceBytes()),
                           double(volumeBytes),
                           hostPeakBytes(),
                           double(s.mlsEvaluations),
                           double(subBricks),
                           double(hullTriangles),
                           double(continued),
                           s.renderMs,
                           compositeMs,
                           double(s.fallbacks),
                           double(s.candidatesVisited),
                           double(s.neighboursUsed),
                           double(s.passes),
                           s.enteredLength,
                           s.skippedLength,
                           s.transparentCells};
    constexpr int kFigures = int(sizeof(RankFigures) / sizeof(double));
    std::vector<RankFigures> all(rank == 0 ? size_t(n) : 0);
    MPI_Gather(&mine, kFigures, MPI_DOUBLE, all.data(), kFigures, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank != 0) return {};

    Rendering out;
    out.image.width = camera.width;
    out.image.height = camera.height;
    out.image.pixels = std::move(image);
    out.evaluations = std::move(evaluations);
    RenderStats& stats = out.stats;
    stats.width = camera.width;
    stats.height = camera.height;
    stats.device = ctx.deviceName();
    stats.skipEmpty = s.skipEmpty;
    stats.stepsPerPass = s.stepsPerPass;
    stats.distribute = options.mode == Distribute::Data ? "data" : "image";
    if (options.mode == Distribute::Data)
        stats.compositing = options.compositing == Compositing::Direct ? "direct" : "reduce_scatter";
    double renderMax = 0.0, compositeMax = 0.0;
    for (int r = 0; r < n; ++r) {
        const RankFigures& f = all[size_t(r)];
        stats.ranks.push_back(RankStats{r, uint64_t(f.samples), uint64_t(f.ghosts),
                                        uint64_t(f.deviceBytes), uint64_t(f.volumeBytes),
                                        uint64_t(f.hostPeakBytes), uint64_t(f.evaluations),
                                        uint64_t(f.bricks), uint64_t(f.hullTriangles),
                                        uint64_t(f.continued),
                                        f.renderMs, f.compositeMs});
        stats.fallbacks += uint64_t(f.fallbacks);
        stats.candidatesVisited += uint64_t(f.candidates);
        stats.neighboursUsed += uint64_t(f.neighbours);
        stats.passes = std::max(stats.passes, uint32_t(f.passes));
        stats.enteredLength += f.enteredLength;
        stats.skippedLength += f.skippedLength;
        stats.transparentCells = f.transparent;
        renderMax = std::max(renderMax, f.renderMs);
        compositeMax = std::max(compositeMax, f.compositeMs);
    }
    stats.renderMs = renderMax + compositeMax;
    summarizeEvaluations(out.evaluations, camera.width, stats);
    return out;
}

#endif

}  // namespace vmls
