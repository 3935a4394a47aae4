// Whole-map tests: regression against direct formula evaluation, batched = single queries,
// determinism, a second storage policy, buffer-full rollback, bad input, map files, the query
// workload and ROC-AUC.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/gmmap/roc_auc.h"
#include "synthetic_room.h"

namespace gleanmer::gmmap {
namespace {

using testing::SyntheticRoom;

CameraIntrinsics qvga() {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 131.25f;  // the TUM field of view at a quarter of the resolution
  k.cx = 79.5f;
  k.cy = 59.5f;
  return k;
}

// Renders frames once per process.
const std::vector<RawDepthImage>& frames(int count = 12) {
  static std::vector<RawDepthImage> cache;
  if (cache.empty()) {
    SyntheticRoom room;
    for (int i = 0; i < count; ++i) {
      cache.push_back(
          room.render(qvga(), SyntheticRoom::trajectory(3 * i), 5000.0f, 0.003f, i + 1));
    }
  }
  return cache;
}

template <class S>
void buildMap(GaussianMap<S>& map, int count = 12) {
  MapBuilder<S> b(map);
  for (int i = 0; i < count; ++i)
    b.integrate(frames()[static_cast<std::size_t>(i)], SyntheticRoom::trajectory(3 * i));
}

std::vector<std::uint8_t> arenaBytes(HostMap& map) {
  const std::uint32_t n = map.store().highWaterBytes();
  std::vector<std::uint8_t> b(n);
  map.store().storage().peek(0, b.data(), n);
  return b;
}

class MapFormats : public ::testing::TestWithParam<NumberFormat> {
 protected:
  GmmapParams params() const {
    GmmapParams p = presetTumRoom();
    p.number_format = GetParam();
    return p;
  }
};

TEST_P(MapFormats, RegressionMatchesDirectFormulaEvaluation) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), params());
  buildMap(map);
  ASSERT_GT(map.occupiedCount(), 5u);
  ASSERT_GT(map.freeCount(), 2u);
  // All Gaussians with their boxes, in double.
  struct G {
    Gaussian g;
    Box3 box;
  };
  std::vector<G> all;
  map.forEachGaussian([&](Handle, const Box3& b, const Gaussian& g) { all.push_back({g, b}); });
  Box3 bounds;
  ASSERT_TRUE(map.bounds(bounds));
  const std::vector<Vec3> qs = trajectoryQueries(bounds, 2000, {3, 0.05f});
  HostRegressor reg(map);
  const GmmapParams& p = map.params();
  int informative = 0;
  for (const Vec3& x : qs) {
    const Occupancy o = reg.query(x);
    const double pi0 = p.unexplored_evidence, s0 = p.unexplored_variance;
    double occ = 0.5 * pi0, var = pi0 * (0.25 + s0);
    double total = pi0;
    for (const G& e : all) {
      if (!boxContains(e.box, x)) continue;
      // Sigma^{-1} via the Cholesky factor in double.
      const Chol3& l = e.g.chol;
      const double l00 = l.l00, l10 = l.l10, l11 = l.l11, l20 = l.l20, l21 = l.l21, l22 = l.l22;
      const double dx = double(x.x) - double(e.g.mean.x), dy = double(x.y) - double(e.g.mean.y),
                   dz = double(x.z) - double(e.g.mean.z);
      const double y0 = dx / l00, y1 = (dy - l10 * y0) / l11, y2 = (dz - l20 * y0 - l21 * y1) / l22;
      const double w =
          double(e.g.w) * std::exp(-0.5 * (y0 * y0 + y1 * y1 + y2 * y2)) / (l00 * l11 * l22);
      if (!e.g.is_free) occ += w, var += w;
      total += w;
    }
    const double ref_occ = occ / total;
    const double ref_var = var / total - ref_occ * ref_occ;
    EXPECT_NEAR(o.occupancy, ref_occ, 1e-5) << x.x << " " << x.y << " " << x.z;
    EXPECT_NEAR(o.variance, ref_var, 1e-5);
    if (std::abs(ref_occ - 0.5) > 0.1) ++informative;
  }
  EXPECT_GT(informative, 100);  // the test points see real Gaussians
  EXPECT_EQ(reg.counters().coordinates, qs.size());
  EXPECT_EQ(reg.counters().batches, qs.size());
}

TEST_P(MapFormats, BatchedQueriesAreBitIdenticalToSingleQueries) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), params());
  buildMap(map);
  Box3 bounds;
  ASSERT_TRUE(map.bounds(bounds));
  const std::vector<Vec3> qs = trajectoryQueries(bounds, 4000, {11, 0.1f});
  HostRegressor single(map), batched(map);
  std::vector<Occupancy> a(qs.size()), b(qs.size());
  single.queryAll(qs, 1, a);
  for (int batch : {4, 16, 64}) {
    batched.resetCounters();
    batched.queryAll(qs, batch, b);
    for (std::size_t i = 0; i < qs.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(a[i].occupancy),
                std::bit_cast<std::uint32_t>(b[i].occupancy))
          << "batch " << batch << " coordinate " << i;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(a[i].variance),
                std::bit_cast<std::uint32_t>(b[i].variance));
    }
    EXPECT_EQ(batched.counters().evaluations, single.counters().evaluations);
    // Batching shares the search: fewer node visits than single queries.
    EXPECT_LT(batched.rtreeCounters().search_node_visits,
              single.rtreeCounters().search_node_visits);
  }
}

TEST_P(MapFormats, TwoRunsGiveIdenticalMapBytes) {
  HostByteStorage s1(8u << 20), s2(8u << 20);
  HostMap m1(s1, qvga(), params()), m2(s2, qvga(), params());
  buildMap(m1);
  buildMap(m2);
  EXPECT_EQ(arenaBytes(m1), arenaBytes(m2));
  EXPECT_EQ(encodeMap(m1), encodeMap(m2));
  EXPECT_EQ(m1.tree().validate(1u << 20), "");
}

// A second storage policy: a byte vector that also logs every access, as the VP's policy
// would route them. The map must come out byte-identical to the host policy's.
class LoggingStorage {
 public:
  explicit LoggingStorage(std::uint32_t cap) : bytes_(cap, 0) {}
  std::uint32_t capacity() const { return static_cast<std::uint32_t>(bytes_.size()); }
  void read(std::uint32_t off, void* dst, std::uint32_t n) {
    check(off, n);
    ++reads;
    read_bytes += n;
    std::memcpy(dst, bytes_.data() + off, n);
  }
  void write(std::uint32_t off, const void* src, std::uint32_t n) {
    check(off, n);
    ++writes;
    write_bytes += n;
    std::memcpy(bytes_.data() + off, src, n);
  }
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const {
    std::memcpy(dst, bytes_.data() + off, n);
  }
  void poke(std::uint32_t off, const void* src, std::uint32_t n) {
    std::memcpy(bytes_.data() + off, src, n);
  }
  std::uint64_t reads = 0, writes = 0, read_bytes = 0, write_bytes = 0;
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void check(std::uint32_t off, std::uint32_t n) const {
    if (static_cast<std::uint64_t>(off) + n > bytes_.size())
      throw std::logic_error("access past capacity");
  }
  std::vector<std::uint8_t> bytes_;
};

TEST_P(MapFormats, ASecondStoragePolicyProducesTheSameBytesAndSeesEveryAccess) {
  HostByteStorage host(8u << 20);
  LoggingStorage logged(8u << 20);
  HostMap a(host, qvga(), params());
  GaussianMap<LoggingStorage> b(logged, qvga(), params());
  buildMap(a);
  MapBuilder<LoggingStorage> builder(b);
  for (int i = 0; i < 12; ++i)
    builder.integrate(frames()[static_cast<std::size_t>(i)], SyntheticRoom::trajectory(3 * i));
  const std::vector<std::uint8_t> ha = arenaBytes(a);
  ASSERT_EQ(a.store().highWaterBytes(), b.store().highWaterBytes());
  EXPECT_TRUE(std::equal(ha.begin(), ha.end(), logged.bytes().begin()));
  // Every record access of the model reached the policy, and the counters agree with it.
  const StorageCounters& t = builder.totals().storage;
  EXPECT_EQ(logged.read_bytes, t.bytes_read);
  // The map constructor wrote the header twice and the empty root node before the builder ran.
  EXPECT_EQ(logged.write_bytes - 2u * 16u - nodeRecordBytes(GetParam()), t.bytes_written);
  EXPECT_EQ(logged.reads, t.gaussian_loads + t.node_loads + t.freelist_reads);
  // Queries agree too.
  Box3 bounds;
  ASSERT_TRUE(a.bounds(bounds));
  const std::vector<Vec3> qs = trajectoryQueries(bounds, 500, {5, 0.1f});
  HostRegressor ra(a);
  Regressor<LoggingStorage> rb(b);
  for (const Vec3& x : qs) {
    const Occupancy oa = ra.query(x), ob = rb.query(x);
    ASSERT_EQ(oa.occupancy, ob.occupancy);
  }
}

TEST_P(MapFormats, DrivingTheStagesOneByOneGivesTheSameMap) {
  // What the VP's engines do: decode and segment row by row, build the free space after the last
  // row, then fuse; the map must be byte-identical to integrate()'s.
  HostByteStorage s1(8u << 20), s2(8u << 20);
  HostMap whole(s1, qvga(), params()), staged(s2, qvga(), params());
  buildMap(whole, 6);
  HostMapBuilder builder(staged);
  FrameProcessor& fp = builder.processor();
  for (int i = 0; i < 6; ++i) {
    const RawDepthImage& img = frames()[static_cast<std::size_t>(i)];
    FrameGaussians local;
    FrameCounters c;
    std::vector<RowPoint> pts;
    fp.beginFrame(local);
    for (int v = 0; v < img.height; ++v) {
      fp.decoder().decodeRow(img, v, pts, c.decode);
      std::vector<Segment> segs, done;
      fp.segmenter().processRow(pts, segs, c.ss);
      fp.fusion().processRow(segs, v == img.height - 1, done, c.sf);
      for (const Segment& cl : done)
        fp.completeCluster(cl, local, c);
    }
    // The free space slab by slab.
    while (fp.freeSpace().processNextSlab(local.free, c.free_space, c.hellinger, c.gaussians)) {
    }
    builder.fuseLocal(local, SyntheticRoom::trajectory(3 * i));
  }
  EXPECT_EQ(arenaBytes(staged), arenaBytes(whole));
}

TEST_P(MapFormats, AFrameThatDoesNotFitIsRolledBackCompletely) {
  // Capacity = what 2 frames need: later frames that need more space are rejected, each one
  // leaving the map exactly as it was; frames that fit (reusing freed records) still go in.
  HostByteStorage big(8u << 20);
  HostMap ref5(big, qvga(), params());
  buildMap(ref5, 2);
  HostByteStorage small(ref5.store().highWaterBytes());
  HostMap map(small, qvga(), params());
  HostMapBuilder b(map);
  HostByteStorage ref_storage(8u << 20);
  HostMap ref(ref_storage, qvga(), params());  // the same frames, minus the rejected ones
  HostMapBuilder rb(ref);
  int rejected = 0;
  for (int i = 0; i < 12; ++i) {
    const std::vector<std::uint8_t> before = arenaBytes(map);
    const std::uint64_t occ = map.occupiedCount(), fr = map.freeCount();
    try {
      b.integrate(frames()[static_cast<std::size_t>(i)], SyntheticRoom::trajectory(3 * i));
      rb.integrate(frames()[static_cast<std::size_t>(i)], SyntheticRoom::trajectory(3 * i));
    } catch (const BufferFullError& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find("buffer full"), std::string::npos);
      EXPECT_EQ(b.lastFrame().frames_rejected, 1u);
      EXPECT_EQ(arenaBytes(map), before) << "frame " << i;
      EXPECT_EQ(map.occupiedCount(), occ);
      EXPECT_EQ(map.freeCount(), fr);
      EXPECT_EQ(map.tree().validate(1u << 20), "");
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_LT(rejected, 10);
  // The map answers queries exactly like a map that never saw the rejected frames.
  HostRegressor r1(map), r2(ref);
  Box3 bounds;
  ASSERT_TRUE(ref.bounds(bounds));
  int informative = 0;
  for (const Vec3& x : trajectoryQueries(bounds, 300, {9, 0.1f})) {
    const float o = r1.query(x).occupancy;
    ASSERT_EQ(o, r2.query(x).occupancy);
    informative += o != 0.5f;
  }
  EXPECT_GT(informative, 30);
  // A storage that cannot even hold the header fails cleanly.
  HostByteStorage tiny(8);
  EXPECT_THROW(HostMap(tiny, qvga(), params()), BufferFullError);
}

TEST_P(MapFormats, MapFileRoundTripAndBadFiles) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), params());
  buildMap(map);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gleanmer_map_test_" + std::string(toString(GetParam())) + "_" +
                             std::to_string(::getpid()) + ".glmap"))
                               .string();
  saveMap(map, path);
  HostByteStorage storage2(8u << 20);
  auto loaded = loadMap(path, storage2);
  EXPECT_EQ(arenaBytes(*loaded), arenaBytes(map));
  EXPECT_EQ(loaded->occupiedCount(), map.occupiedCount());
  EXPECT_EQ(loaded->freeCount(), map.freeCount());
  EXPECT_EQ(loaded->params().number_format, GetParam());
  // The loaded map keeps growing exactly like the original.
  HostMapBuilder b1(map), b2(*loaded);
  b1.integrate(frames()[0], SyntheticRoom::trajectory(0));
  b2.integrate(frames()[0], SyntheticRoom::trajectory(0));
  EXPECT_EQ(arenaBytes(*loaded), arenaBytes(map));

  const std::vector<std::uint8_t> good = readFileBytes(path);
  auto expectError = [&](std::vector<std::uint8_t> bytes, const std::string& needle) {
    HostByteStorage s(8u << 20);
    try {
      decodeMap(std::span<const std::uint8_t>(bytes), s, "test.glmap");
      ADD_FAILURE() << "expected MapFileError containing '" << needle << "'";
    } catch (const MapFileError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("test.glmap"), std::string::npos) << e.what();
    }
  };
  expectError(std::vector<std::uint8_t>(good.begin(), good.begin() + 20), "truncated");
  expectError(std::vector<std::uint8_t>(good.begin(), good.end() - 1), "truncated");
  expectError({}, "truncated");
  auto bad = good;
  bad[0] = 'X';
  expectError(bad, "wrong magic");
  bad = good;
  bad[8] = 2;
  expectError(bad, "version 2 is not supported");
  bad = good;
  bad[bad.size() / 2] ^= 0x40;
  expectError(bad, "checksum");
  bad = good;
  bad.push_back(0);
  expectError(bad, "unexpected bytes");
  // A structurally broken tree with a valid checksum is caught by the validation.
  {
    MapFileContents c = decodeMapFile(good, "x");
    std::uint32_t root;
    std::memcpy(&root, c.arena.data() + 12, 4);
    c.arena[root] = 200;  // node count 200 > 8
    const std::vector<std::uint8_t> corrupt = encodeMapFile(c.intrinsics, c.params, c.arena);
    expectError(corrupt, "count");
  }
  EXPECT_THROW(loadMap("/nonexistent/dir/map.glmap", storage2), MapFileError);
  std::filesystem::remove(path);
}

// Arena surgery for the structure checks: a saved map's arena, the records in it, and the file
// bytes again with the checksum recomputed (so only the structure checks can refuse it).
struct ArenaEditor {
  MapFileContents c;
  NumberFormat fmt;
  std::uint32_t header(int i) const {
    std::uint32_t v;
    std::memcpy(&v, c.arena.data() + 4 * i, 4);
    return v;
  }
  Node node(Handle h) const { return decodeNode(c.arena.data() + h, fmt); }
  void setNode(Handle h, const Node& n) { encodeNode(n, fmt, c.arena.data() + h); }
  Gaussian gaussian(Handle h) const { return decodeGaussian(c.arena.data() + h, fmt); }
  void setGaussian(Handle h, const Gaussian& g) { encodeGaussian(g, fmt, c.arena.data() + h); }
  Handle root() const { return header(3); }
  Handle firstLeafNode() const {
    Handle h = root();
    while (!node(h).isLeaf())
      h = node(h).entries[0].handle;
    return h;
  }
  std::vector<std::uint8_t> file() const { return encodeMapFile(c.intrinsics, c.params, c.arena); }
};

std::string loadError(const std::vector<std::uint8_t>& bytes) {
  HostByteStorage s(8u << 20);
  try {
    decodeMap(std::span<const std::uint8_t>(bytes), s, "bad.glmap");
  } catch (const MapFileError& e) {
    return e.what();
  }
  return "";
}

TEST_P(MapFormats, MapFilesWithAValidChecksumButABrokenStructureAreRefused) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), params());
  buildMap(map, 6);
  const std::vector<std::uint8_t> good = encodeMap(map);
  const ArenaEditor base{decodeMapFile(good, "x"), GetParam()};
  ASSERT_FALSE(base.node(base.root()).isLeaf()) << "the test needs a tree of two levels or more";
  ASSERT_EQ(loadError(base.file()), "");
  auto expectRefused = [&](const ArenaEditor& e, const std::string& needle) {
    const std::string err = loadError(e.file());
    EXPECT_EQ(err.rfind("bad.glmap: ", 0), 0u) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << "'" << err << "' lacks '" << needle << "'";
    EXPECT_NE(err.find("(record "), std::string::npos) << err;
  };
  const Handle leaf = base.firstLeafNode();
  {  // Two leaf entries with one Gaussian handle.
    ArenaEditor e = base;
    Node n = e.node(leaf);
    n.entries[1].handle = n.entries[0].handle;
    e.setNode(leaf, n);
    expectRefused(e, "duplicate handle");
  }
  {  // A DAG: the root's second entry reaches the first child again (box copied so it covers).
    ArenaEditor e = base;
    Node r = e.node(e.root());
    r.entries[1] = r.entries[0];
    e.setNode(e.root(), r);
    expectRefused(e, "reached twice from the root (not a tree)");
  }
  {  // A leaf entry pointing at an R-tree node record.
    ArenaEditor e = base;
    Node n = e.node(leaf);
    n.entries[0].handle = e.root();
    e.setNode(leaf, n);
    expectRefused(e, "leaf Gaussian handle lands on R-tree node");
  }
  {  // A leaf entry off its record by 2 bytes (misaligned) and by a whole word (overlap).
    ArenaEditor e = base;
    Node n = e.node(leaf);
    n.entries[0].handle += 2;
    e.setNode(leaf, n);
    expectRefused(e, "misaligned");
    e = base;
    n = e.node(leaf);
    n.entries[0].handle += 4;
    e.setNode(leaf, n);
    expectRefused(e, "misaligned");
  }
  {  // A live leaf Gaussian also on the Gaussian free list.
    ArenaEditor e = base;
    const Handle g = e.node(leaf).entries[0].handle;
    std::memcpy(e.c.arena.data() + 4, &g, 4);  // the Gaussian free-list head
    expectRefused(e, "free-list Gaussian record handle lands on leaf Gaussian");
  }
  {  // Cholesky diagonals so small that det L underflows (finite, positive, but useless).
    ArenaEditor e = base;
    const Handle g = e.node(leaf).entries[0].handle;
    Gaussian x = e.gaussian(g);
    x.chol.l00 = x.chol.l11 = x.chol.l22 = 1e-20f;
    e.setGaussian(g, x);
    expectRefused(e, "Cholesky diagonal 1e-20");
    x.chol.l00 = x.chol.l11 = x.chol.l22 = 0.5f * kMinCholeskyDiagonal;
    e.setGaussian(g, x);
    expectRefused(e, "Cholesky diagonal");
  }
  {  // A huge weight W.
    ArenaEditor e = base;
    const Handle g = e.node(leaf).entries[0].handle;
    Gaussian x = e.gaussian(g);
    x.w = 1e20f;
    e.setGaussian(g, x);
    expectRefused(e, "weight W = 1");  // 1e20 in float32, rounded in float19
  }
  {  // An allocated slot that neither the tree nor a free list owns (a lost record).
    ArenaEditor e = base;
    const std::uint32_t hw = e.header(0) + gaussianSlotBytes(GetParam());
    e.c.arena.resize(hw, 0);
    std::memcpy(e.c.arena.data(), &hw, 4);
    expectRefused(e, "owned by no record");
  }
  {  // A cycle in the Gaussian free list: a spare slot at the end that links to itself.
    ArenaEditor e = base;
    const std::uint32_t slot = e.header(0);
    const std::uint32_t hw = slot + gaussianSlotBytes(GetParam());
    e.c.arena.resize(hw, 0);
    std::memcpy(e.c.arena.data(), &hw, 4);
    std::memcpy(e.c.arena.data() + 4, &slot, 4);
    std::memcpy(e.c.arena.data() + slot, &slot, 4);
    expectRefused(e, "free list has a cycle");
    // The same slot as a proper one-record free list loads.
    const std::uint32_t next = base.header(1);
    std::memcpy(e.c.arena.data() + slot, &next, 4);
    EXPECT_EQ(loadError(e.file()), "");
  }
}

TEST_P(MapFormats, RandomByteFlipsWithAFixedChecksumAreRefusedOrGiveFiniteAnswers) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), params());
  buildMap(map, 6);
  const std::vector<std::uint8_t> good = encodeMap(map);
  Box3 bounds;
  ASSERT_TRUE(map.bounds(bounds));
  const std::vector<Vec3> queries = trajectoryQueries(bounds, 60, {5, 0.1f});
  std::mt19937 rng(12345);
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 9)(rng);
    bytes[at] ^= static_cast<std::uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
    const std::uint64_t sum =
        mapFileChecksum(std::span<const std::uint8_t>(bytes).first(bytes.size() - 8));
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
    HostByteStorage s(8u << 20);
    std::unique_ptr<HostMap> m;
    try {
      m = decodeMap(std::span<const std::uint8_t>(bytes), s, "flip.glmap");
    } catch (const MapFileError& e) {
      EXPECT_NE(std::string(e.what()).find("flip.glmap: "), std::string::npos) << e.what();
      ++refused;
      continue;
    }
    ++accepted;
    EXPECT_EQ(m->tree().validate(1u << 20), "") << "byte " << at;
    m->forEachGaussian([&](Handle h, const Box3&, const Gaussian& g) {
      EXPECT_EQ(gaussianProblem(g), "") << "byte " << at << " record " << h;
    });
    HostRegressor r(*m);
    for (const Vec3& x : queries) {
      const auto q = r.query(x);
      ASSERT_TRUE(std::isfinite(q.occupancy) && std::isfinite(q.variance))
          << "byte " << at << " flipped: query answer " << q.occupancy << " / " << q.variance;
    }
  }
  EXPECT_EQ(refused + accepted, 200);
  EXPECT_GT(refused, 0);
}

INSTANTIATE_TEST_SUITE_P(Formats, MapFormats,
                         ::testing::Values(NumberFormat::kFloat32, NumberFormat::kFloat19),
                         [](const ::testing::TestParamInfo<NumberFormat>& p) {
                           return std::string(toString(p.param));
                         });

TEST(MapBuilderInput, BadFramesAndPosesGiveClearErrorsAndLeaveTheMapUnchanged) {
  HostByteStorage storage(8u << 20);
  HostMap map(storage, qvga(), presetTumRoom());
  HostMapBuilder b(map);
  b.integrate(frames()[0], SyntheticRoom::trajectory(0));
  const std::vector<std::uint8_t> before = arenaBytes(map);
  auto expectInputError = [&](auto&& call, const std::string& needle) {
    try {
      call();
      ADD_FAILURE() << "expected InputError containing '" << needle << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(arenaBytes(map), before);
  };
  RawDepthImage empty = frames()[0];
  std::fill(empty.units.begin(), empty.units.end(), 0);
  expectInputError([&] { b.integrate(empty, SyntheticRoom::trajectory(0)); },
                   "no valid depth pixel");
  DepthImage nan_frame;
  nan_frame.width = 160;
  nan_frame.height = 120;
  nan_frame.metres.assign(160 * 120, std::nanf(""));
  expectInputError([&] { b.integrate(nan_frame, SyntheticRoom::trajectory(0)); },
                   "no valid depth pixel");
  Pose scaled = SyntheticRoom::trajectory(0);
  scaled.rotation *= 1.1f;
  expectInputError([&] { b.integrate(frames()[0], scaled); }, "not a rotation");
  Pose mirrored = SyntheticRoom::trajectory(0);
  mirrored.rotation.col(0) *= -1.0f;  // det = -1
  expectInputError([&] { b.integrate(frames()[0], mirrored); }, "not a rotation");
  Pose nan_pose = SyntheticRoom::trajectory(0);
  nan_pose.translation.x() = std::nanf("");
  expectInputError([&] { b.integrate(frames()[0], nan_pose); }, "not finite");
  RawDepthImage wrong = frames()[0];
  wrong.width = 80;
  expectInputError([&] { b.integrate(wrong, SyntheticRoom::trajectory(0)); }, "units for 80x120");
  RawDepthImage wrong_size;
  wrong_size.width = 80;
  wrong_size.height = 60;
  wrong_size.units.assign(80 * 60, 5000);
  expectInputError([&] { b.integrate(wrong_size, SyntheticRoom::trajectory(0)); },
                   "the camera is 160x120");
  RawDepthImage zero_scale = frames()[0];
  zero_scale.scale = 0.0f;
  expectInputError([&] { b.integrate(zero_scale, SyntheticRoom::trajectory(0)); }, "scale");
  // Queries: non-finite coordinates.
  HostRegressor r(map);
  EXPECT_THROW(r.query({std::nanf(""), 0.0f, 0.0f}), InputError);
  // Parameters and intrinsics.
  GmmapParams bad = presetTumRoom();
  bad.noise_floor = -1.0f;
  HostByteStorage s2(1u << 20);
  try {
    HostMap m2(s2, qvga(), bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("noise_floor"), std::string::npos);
  }
  CameraIntrinsics k = qvga();
  k.fx = 0.0f;
  EXPECT_THROW(HostMap(s2, k, presetTumRoom()), InputError);
}

TEST(QueryWorkload, DeterministicPiecewiseLinearAndInsideTheRegion) {
  const Box3 region{{-1, -2, 0}, {5, 4, 3}};
  const auto a = trajectoryQueries(region, 5000, {77, 0.1f});
  const auto b = trajectoryQueries(region, 5000, {77, 0.1f});
  const auto c = trajectoryQueries(region, 5000, {78, 0.1f});
  ASSERT_EQ(a.size(), 5000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  int close = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(boxContains(region, a[i]));
    if (i > 0 && norm(a[i] - a[i - 1]) <= 0.1001f) ++close;
  }
  EXPECT_GT(close, 4500);  // successive coordinates 0.1 m apart except at waypoints
  EXPECT_THROW(trajectoryQueries({{0, 0, 0}, {-1, 1, 1}}, 10), InputError);
}

TEST(RocAuc, HandComputedValues) {
  const std::vector<ScoredLabel> perfect = {
      {0.1f, false}, {0.2f, false}, {0.8f, true}, {0.9f, true}};
  EXPECT_DOUBLE_EQ(rocAuc(perfect), 1.0);
  const std::vector<ScoredLabel> inverted = {{0.9f, false}, {0.1f, true}};
  EXPECT_DOUBLE_EQ(rocAuc(inverted), 0.0);
  // All tied: 0.5.
  const std::vector<ScoredLabel> tied = {{0.5f, false}, {0.5f, true}, {0.5f, true}};
  EXPECT_DOUBLE_EQ(rocAuc(tied), 0.5);
  // 3 positives, 2 negatives: pairs (p > n) = 5 of 6, one tie counts 1/2 -> (5 + 0.5) / 6.
  const std::vector<ScoredLabel> mixed = {
      {0.2f, false}, {0.6f, false}, {0.6f, true}, {0.7f, true}, {0.9f, true}};
  EXPECT_DOUBLE_EQ(rocAuc(mixed), 5.5 / 6.0);
  EXPECT_TRUE(std::isnan(rocAuc(std::vector<ScoredLabel>{{0.3f, true}})));
}

}  // namespace
}  // namespace gleanmer::gmmap
