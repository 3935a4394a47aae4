// VcdWriter (kernel-free text) and VcdTracer (probes sampled at every time step of a running
// simulation; the file is what GTKWave reads).
#include "gleanmer/platform/vcd.h"

#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <set>
#include <sstream>
#include <systemc>

#include "gleanmer/platform/config_block.h"
#include "synthetic_source.h"

using namespace gleanmer::platform;

TEST(VcdWriter, HeaderDumpvarsAndChangesOnly) {
  std::ostringstream out;
  VcdWriter w(out);
  EXPECT_EQ(w.declare("cpu", "sleeping", 1), 0u);
  EXPECT_EQ(w.declare("io", "fifo", 4), 1u);
  w.sample(0, {0, 3});
  w.sample(8000, {1, 3});   // only the wire changes
  w.sample(16000, {1, 3});  // nothing changes: no time stamp
  w.sample(24000, {0, 0});
  EXPECT_EQ(out.str(),
            "$version gleanmer-vp $end\n$timescale 1 ps $end\n"
            "$scope module cpu $end\n$var wire 1 ! sleeping $end\n$upscope $end\n"
            "$scope module io $end\n$var wire 4 \" fifo $end\n$upscope $end\n"
            "$enddefinitions $end\n"
            "#0\n$dumpvars\n0!\nb11 \"\n$end\n"
            "#8000\n1!\n"
            "#24000\n0!\nb0 \"\n");
  EXPECT_THROW(w.declare("cpu", "late", 1), std::logic_error);
}

TEST(VcdWriter, IdentifiersStayUnique) {
  std::ostringstream out;
  VcdWriter w(out);
  for (int i = 0; i < 200; ++i) {
    std::string name = std::to_string(i);  // (not "n" + ...: GCC 12's -Wrestrict false positive)
    w.declare("s", name, 1);
  }
  w.sample(0, std::vector<std::uint64_t>(200, 0));
  std::set<std::string> ids;
  std::istringstream in(out.str());
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("$var", 0) == 0) {
      std::istringstream l(line);
      std::string var, wire, width, id;
      l >> var >> wire >> width >> id;
      EXPECT_TRUE(ids.insert(id).second) << id;
    }
  }
  EXPECT_EQ(ids.size(), 200u);
}

namespace {
struct Toggler : sc_core::sc_module {
  bool flag = false;
  unsigned level = 0;
  SC_HAS_PROCESS(Toggler);
  explicit Toggler(sc_core::sc_module_name n) : sc_module(n) { SC_THREAD(run); }
  void run() {
    wait(10, sc_core::SC_NS);
    flag = true;
    level = 2;
    wait(5, sc_core::SC_NS);
    flag = false;  // a zero-time pulse below is invisible: the time step's last value counts
    flag = true;
    flag = false;
    wait(5, sc_core::SC_NS);
    level = 1;
  }
};
}  // namespace

TEST(VcdTracer, SamplesProbesAtEveryTimeStep) {
  const std::string path = ::testing::TempDir() + "/tracer_test.vcd";
  Toggler t("t");
  {
    VcdTracer vcd(path);
    vcd.add("t", "flag", 1, [&t] { return t.flag ? 1u : 0u; });
    vcd.add("t", "level", 2, [&t] { return t.level; });
    vcd.start();
    sc_core::sc_start();
    vcd.close();
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("$dumpvars\n0!\nb0 \"\n$end\n"), std::string::npos) << text;
  EXPECT_NE(text.find("#10000\n1!\nb10 \"\n#15000\n0!\n#20000\nb1 \"\n"), std::string::npos)
      << text;
}

namespace {
// A value change every nanosecond for a millisecond: megabytes of VCD.
struct Counter : sc_core::sc_module {
  unsigned value = 0;
  SC_HAS_PROCESS(Counter);
  explicit Counter(sc_core::sc_module_name n) : sc_module(n) { SC_THREAD(run); }
  void run() {
    for (int i = 0; i < 1000000; ++i) {
      wait(1, sc_core::SC_NS);
      ++value;
    }
  }
};
}  // namespace

// A VCD that cannot be written stops the simulation at the first failed write, and close()
// names the file.
TEST(VcdTracer, AFailedWriteStopsTheSimulationAndCloseThrows) {
  Counter c("c");
  VcdTracer vcd("/dev/full");
  vcd.add("c", "value", 32, [&c] { return c.value; });
  vcd.start();
  sc_core::sc_start();
  EXPECT_LT(sc_core::sc_time_stamp(), sc_core::sc_time(1, sc_core::SC_MS)) << "not stopped";
  EXPECT_LT(c.value, 100000u);
  try {
    vcd.close();
    ADD_FAILURE() << "close() did not throw";
  } catch (const gleanmer::output_file::OutputFileError& e) {
    EXPECT_STREQ(e.what(), "/dev/full: cannot write: No space left on device");
  }
}

TEST(VcdTracer, AMissingFolderIsRefusedAtConstruction) {
  const std::string path = ::testing::TempDir() + "/no_such_folder/w.vcd";
  try {
    VcdTracer vcd(path);
    ADD_FAILURE() << "no error";
  } catch (const gleanmer::output_file::OutputFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot write"), std::string::npos) << e.what();
  }
}

TEST(ConfigBlock, FilledFromTheSource) {
  gleanmer::testing::SyntheticSource src(48, 20, 7);
  const gleanmer_config_block b = configBlockFor(src, 5000.0f, 3);
  EXPECT_EQ(b.magic, GLEANMER_CONFIG_MAGIC);
  EXPECT_EQ(b.size, sizeof(gleanmer_config_block));
  EXPECT_EQ(b.frames, 7u);
  EXPECT_EQ(b.report_every, 3u);
  EXPECT_EQ(b.width, 48u);
  EXPECT_EQ(b.height, 20u);
  EXPECT_EQ(b.fy, 110.0f);
  EXPECT_EQ(b.depth_scale, 5000.0f);
  EXPECT_EQ(b.max_depth, 6.0f);
  EXPECT_EQ(b.thresholds[GLEANMER_THR_NCHECK_T], 16u);
  EXPECT_EQ(std::bit_cast<float>(b.thresholds[GLEANMER_THR_NOISE_FLOOR]), src.params().noise_floor);
}
