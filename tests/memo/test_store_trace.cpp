// StoreTrace, the record of a CamStore's Morton instructions: the exact text of the file, the write-read
// round trip on random traces, recording from a CamStore and replaying into a fresh one (evictions,
// full lines and invalidations included), and the one-line errors on bad trace files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "memo_config.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;

CamConfig cam_config(std::size_t lines, std::size_t entries, Replacement r, std::uint64_t seed = 1) {
  CamConfig c;
  c.memo = test::memo_config(lines, entries, r, 1, seed);
  return c;
}

/// A fresh file name in the temp directory (removed by the fixture).
class StoreTraceFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mortonplan-store-trace-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name) const { return dir_ / name; }
  fs::path dir_;
};

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(StoreTrace, TextIsTheDocumentedFormat) {
  CamConfig c = cam_config(512, 8, Replacement::Lru);
  StoreTrace trace(c);
  trace.append_update(0x0000'0005'0000'0003ULL, 7, CamStore::entry_word(42, CollisionState::NoCollision));
  trace.append_col(0x1'0000'0002ULL, 0x10, 1);
  trace.append_nn(3, 4, CamStore::kNoAddress);
  trace.append_nn(3, 4, 0x2a);
  const std::vector<std::uint32_t> nodes = {9, 0xab, 0};
  trace.append_line(0, 0, nodes);
  trace.append_line(1, 2, {});
  trace.append_inval(0xffff'ffff'ffff'ffffULL, 0);
  EXPECT_EQ(trace.to_text(),
            "# mortonplan store trace v1 lines=512 entries=8 mask_bits=18 col_mask_bits=-1 latency=2 "
            "replacement=lru\n"
            "# seed=1\n"
            "U 500000003 7 2a\n"
            "C 100000002 10 1\n"
            "N 3 4 ffffffffffffff\n"
            "N 3 4 2a\n"
            "L 0 0 3 9 ab 0\n"
            "L 1 2 0\n"
            "I ffffffffffffffff 0\n");
  const CamCounts n = trace.counts();
  EXPECT_EQ(n.update, 1u);
  EXPECT_EQ(n.col, 1u);
  EXPECT_EQ(n.nn, 2u);
  EXPECT_EQ(n.line, 2u);
  EXPECT_EQ(n.inval, 1u);
  EXPECT_THAT(std::vector<std::uint32_t>(trace.line_nodes(trace.records()[4]).begin(),
                                         trace.line_nodes(trace.records()[4]).end()),
              ::testing::ElementsAre(9u, 0xabu, 0u));
  EXPECT_TRUE(trace.line_nodes(trace.records()[5]).empty());
  EXPECT_TRUE(trace.line_nodes(trace.records()[0]).empty());
}

// The example of docs/hardware.md, "Store traces".
TEST(StoreTrace, TheDocumentedExampleReplays) {
  const StoreTrace t = StoreTrace::parse(
      "# mortonplan store trace v1 lines=512 entries=8 mask_bits=18 col_mask_bits=-1 latency=2 replacement=lru\n"
      "# seed=1\n"
      "U 2800000027 0 5\n"
      "U 2800000027 0 1ffffffffffffff\n"
      "C 2800000027 0 1\n"
      "N 2800000027 0 5\n"
      "L 2800000027 0 1 5\n",
      "example");
  CamStore cam(t.config());
  EXPECT_EQ(replay(t, cam), std::nullopt);
  EXPECT_EQ(cam.config().lines(), 512u);
}

TEST(StoreTrace, ParseAcceptsCommentsAndAMissingFinalLineFeed) {
  const StoreTrace t = StoreTrace::parse(
      "# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=5 latency=0 replacement=random\n"
      "# a comment\n"
      "#\n"
      "U 1 2 ff00000000000001\n"
      "I 1 2",
      "t.trace");
  EXPECT_EQ(t.config().lines(), 4u);
  EXPECT_EQ(t.config().entries_per_line(), 2u);
  EXPECT_EQ(t.config().memo.capacity_bytes, 4u * 2u * 8u);
  EXPECT_EQ(t.config().memo.entry_bytes, 8u);
  EXPECT_EQ(t.config().mask_bits, 3);
  EXPECT_EQ(t.config().col_mask_bits, 5);
  EXPECT_EQ(t.config().latency_cycles, 0u);
  EXPECT_EQ(t.config().memo.replacement, Replacement::Random);
  EXPECT_EQ(t.config().memo.seed, 1u);  // no seed line: the default
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.records()[0], (TraceRecord{1, 2, 0xff00000000000001ULL, 0, TraceOp::Update}));
  EXPECT_EQ(t.records()[1], (TraceRecord{1, 2, 0, 0, TraceOp::Inval}));
}

// A random trace under a random (valid) config.
StoreTrace random_trace(std::mt19937_64& rng, std::size_t records) {
  auto below = [&](std::uint64_t n) { return rng() % n; };
  CamConfig c = cam_config(1 + below(2000), 1 + below(16), Replacement(below(3)), rng());
  c.mask_bits = int(below(64));
  c.col_mask_bits = int(below(65)) - 1;
  c.latency_cycles = std::uint32_t(rng());
  StoreTrace t(c);
  // Operands: full 64-bit values, or small ones (short hex), or zero.
  auto operand = [&] {
    switch (below(3)) {
      case 0:
        return rng();
      case 1:
        return below(100);
      default:
        return std::uint64_t{0};
    }
  };
  std::vector<std::uint32_t> nodes;
  for (std::size_t i = 0; i < records; ++i) {
    const std::uint64_t xy = operand(), tt = operand();
    switch (below(5)) {
      case 0:
        t.append_update(xy, tt, operand());
        break;
      case 1:
        t.append_col(xy, tt, below(3));
        break;
      case 2:
        t.append_nn(xy, tt, below(2) ? CamStore::kNoAddress : (rng() & CamStore::kNoAddress));
        break;
      case 3: {
        nodes.resize(below(c.entries_per_line() + 1));
        for (auto& a : nodes) a = std::uint32_t(below(0xffff'ffffULL));  // node indices: at most fffffffe
        t.append_line(xy, tt, nodes);
        break;
      }
      default:
        t.append_inval(xy, tt);
        break;
    }
  }
  return t;
}

TEST_F(StoreTraceFile, WriteReadRoundTripIsExactOnRandomTraces) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20; ++k) {
    const StoreTrace t = random_trace(rng, k == 0 ? 0 : 1 + rng() % 3000);
    const fs::path f = file("t" + std::to_string(k) + ".trace");
    t.write(f);
    const StoreTrace back = StoreTrace::read(f);
    EXPECT_TRUE(back == t) << "trace " << k;
    EXPECT_EQ(back.records(), t.records()) << "trace " << k;
    EXPECT_EQ(back.addresses(), t.addresses()) << "trace " << k;
    EXPECT_EQ(back.config().memo.seed, t.config().memo.seed);
    EXPECT_EQ(slurp(f), t.to_text());
    EXPECT_TRUE(StoreTrace::parse(t.to_text(), "x") == t);
  }
}

// A trace written in chunks: larger than the writer's 1 MiB buffer.
TEST_F(StoreTraceFile, LargeTraceRoundTrips) {
  std::mt19937_64 rng(11);
  const StoreTrace t = random_trace(rng, 60000);
  t.write(file("big.trace"));
  ASSERT_GT(fs::file_size(file("big.trace")), std::uintmax_t{1} << 20);
  EXPECT_TRUE(StoreTrace::read(file("big.trace")) == t);
}

struct Driven {
  StoreTrace trace;
  MemoStats stats;
  CamCounts counts;
  bool full_line = false;  // some morton_line returned a whole line
};

// Drives a 4 x 4 CAM with random instructions over a small key space (64 codes: 8 node cells of 8 codes
// for 4 lines), recording them; Update words include non-node addresses and non-canonical state bytes.
Driven drive(const CamConfig& c, std::uint64_t seed, std::size_t n) {
  CamStore cam(c);
  Driven d;
  cam.set_trace(&d.trace);
  std::mt19937_64 rng(seed);
  auto below = [&](std::uint64_t m) { return rng() % m; };
  auto high = [&] { return below(8) == 0 ? (rng() << 21) : 0; };  // bits above 21, which the CAM ignores
  std::vector<std::uint32_t> buf(c.entries_per_line());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t xy = CamStore::pack_xy(std::uint32_t(below(4) | high()), std::uint32_t(below(4) | high()));
    const std::uint64_t t = below(4) | high();
    switch (below(10)) {
      case 0:
      case 1:
      case 2:
      case 3: {
        const std::uint64_t addr = below(6) == 0 ? CamStore::kNoAddress : below(40);
        const std::uint64_t state = below(5);  // 3 and 4 read as Miss
        cam.morton_update(xy, t, (state << 56) | addr);
        break;
      }
      case 4:
      case 5:
        cam.morton_col(xy, t);
        break;
      case 6:
        cam.morton_nn(xy, t);
        break;
      case 7:
      case 8:
        d.full_line |= cam.morton_line(xy, t, buf) == buf.size();
        break;
      default:
        if (below(2) == 0)
          cam.morton_inval(xy, t);
        else
          cam.morton_col(xy, t);
        break;
    }
  }
  d.stats = cam.stats();
  d.counts = cam.counts();
  return d;
}

bool counts_eq(const CamCounts& a, const CamCounts& b) {
  return a.update == b.update && a.col == b.col && a.nn == b.nn && a.line == b.line && a.inval == b.inval;
}

TEST_F(StoreTraceFile, ReplayIntoAFreshStoreGivesEveryRecordedAnswer) {
  for (const Replacement r : {Replacement::Lru, Replacement::Fifo, Replacement::Random}) {
    for (const int col : {-1, 4}) {
      SCOPED_TRACE(std::string(to_string(r)) + " col_mask_bits " + std::to_string(col));
      CamConfig c = cam_config(4, 4, r, 99);
      c.mask_bits = 3;
      c.col_mask_bits = col;
      const Driven d = drive(c, 5, 6000);
      // The store went through every regime.
      EXPECT_GT(d.stats.evictions, 100u);
      EXPECT_GT(d.stats.invalidations, 10u);
      EXPECT_GT(d.stats.nn_hits, 100u);
      EXPECT_GT(d.stats.col_hits, 50u);
      EXPECT_TRUE(d.full_line);
      // Every instruction has its record, the config is the store's.
      EXPECT_EQ(d.trace.size(), d.counts.total());
      EXPECT_TRUE(counts_eq(d.trace.counts(), d.counts));
      EXPECT_EQ(d.trace.config().lines(), 4u);
      EXPECT_EQ(d.trace.config().memo.seed, 99u);

      // Replayed as recorded, and through the file.
      const fs::path f = file("replay.trace");
      d.trace.write(f);
      const StoreTrace back = StoreTrace::read(f);
      for (const StoreTrace* t : {&d.trace, &back}) {
        CamStore fresh(t->config());
        EXPECT_EQ(replay(*t, fresh), std::nullopt);
        EXPECT_TRUE(counts_eq(fresh.counts(), d.counts));
        EXPECT_EQ(fresh.stats().evictions, d.stats.evictions);
        EXPECT_EQ(fresh.stats().nn_hits, d.stats.nn_hits);
      }

      // The replay by hand, answer by answer.
      CamStore fresh(back.config());
      std::vector<std::uint32_t> buf(back.config().entries_per_line());
      std::size_t checked = 0;
      for (const TraceRecord& rec : back.records()) {
        switch (rec.op) {
          case TraceOp::Update:
            fresh.morton_update(rec.xy, rec.t, rec.value);
            break;
          case TraceOp::Col:
            ASSERT_EQ(fresh.morton_col(rec.xy, rec.t), rec.value) << "record " << checked;
            break;
          case TraceOp::Nn:
            ASSERT_EQ(fresh.morton_nn(rec.xy, rec.t), rec.value) << "record " << checked;
            break;
          case TraceOp::Line: {
            const std::size_t n = fresh.morton_line(rec.xy, rec.t, buf);
            const auto want = back.line_nodes(rec);
            ASSERT_EQ(std::vector<std::uint32_t>(buf.begin(), buf.begin() + std::ptrdiff_t(n)),
                      std::vector<std::uint32_t>(want.begin(), want.end()))
                << "record " << checked;
            break;
          }
          case TraceOp::Inval:
            fresh.morton_inval(rec.xy, rec.t);
            break;
        }
        ++checked;
      }
      EXPECT_EQ(checked, d.counts.total());
    }
  }
}

TEST(StoreTrace, ReplayFindsTheFirstWrongAnswer) {
  CamConfig c = cam_config(4, 4, Replacement::Lru);
  c.mask_bits = 3;
  const Driven d = drive(c, 3, 2000);
  // Flip the first collision answer (0 <-> 2); record i is line i + 2 (after the header and the seed).
  std::vector<std::string> lines;
  {
    std::istringstream in(d.trace.to_text());
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  std::size_t index = 0;
  while (d.trace.records()[index].op != TraceOp::Col) ++index;
  std::string& l = lines[index + 2];
  ASSERT_EQ(l[0], 'C');
  l.back() = l.back() == '0' ? '2' : '0';
  std::string text;
  for (const std::string& x : lines) text += x + "\n";
  const StoreTrace bad = StoreTrace::parse(text, "bad");
  CamStore fresh(bad.config());
  EXPECT_EQ(replay(bad, fresh), index);
}

TEST(StoreTrace, StoreWithoutTraceRecordsNothingAndCellCallsAreNotRecorded) {
  CamConfig c = cam_config(4, 4, Replacement::Lru);
  CamStore cam(c);
  EXPECT_EQ(cam.trace(), nullptr);
  cam.morton_update(1, 2, CamStore::entry_word(3, CollisionState::NoCollision));
  StoreTrace trace;
  cam.set_trace(&trace);
  EXPECT_EQ(cam.trace(), &trace);
  EXPECT_EQ(trace.config().mask_bits, c.mask_bits);
  EXPECT_EQ(trace.config().lines(), 4u);
  const std::uint64_t cell = cam.node_cell(1, 2);
  cam.nearest(cell);
  cam.collision(cell);
  cam.update(cell, 5, CollisionState::Miss);
  std::vector<std::uint32_t> buf(4);
  cam.nodes(cell, buf);
  cam.invalidate(cell);
  EXPECT_TRUE(trace.empty());
  EXPECT_EQ(cam.morton_nn(1, 2), CamStore::kNoAddress);  // invalidated above
  cam.set_trace(nullptr);
  cam.morton_nn(1, 2);
  ASSERT_EQ(trace.size(), 1u);
  EXPECT_EQ(trace.records()[0], (TraceRecord{1, 2, CamStore::kNoAddress, 0, TraceOp::Nn}));
}

// ---- bad trace files -------------------------------------------------------------------------------

constexpr const char* kHeader =
    "# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=-1 latency=2 replacement=lru\n";

void expect_bad(const std::string& text, const std::string& message) {
  SCOPED_TRACE(text);
  EXPECT_THROWS_MESSAGE(StoreTrace::parse(text, "t.trace"), InputError, ::testing::StrEq(message));
}

TEST(StoreTrace, BadHeaderIsOneLineNamingFileAndLine) {
  expect_bad("", "t.trace:1: empty file (expected the header '# mortonplan store trace v1 lines=...')");
  expect_bad("U 1 2 3\n",
             "t.trace:1: not a store trace header: 'U 1 2 3' (expected '# mortonplan store trace v1 lines=...')");
  expect_bad("# mortonplan store trace v2 lines=4\n",
             "t.trace:1: unsupported store trace version in '# mortonplan store trace v2 lines=4' (expected v1)");
  expect_bad("# mortonplan store trace v1\n",
             "t.trace:1: header: missing lines= (expected the keys lines, entries, mask_bits, col_mask_bits, "
             "latency, replacement in that order)");
  expect_bad("# mortonplan store trace v1 lines=4 mask_bits=3 entries=2 col_mask_bits=-1 latency=2 replacement=lru\n",
             "t.trace:1: header: expected entries=, found 'mask_bits=3' (keys: lines, entries, mask_bits, "
             "col_mask_bits, latency, replacement in that order)");
  expect_bad("# mortonplan store trace v1 lines=0 entries=2 mask_bits=3 col_mask_bits=-1 latency=2 replacement=lru\n",
             "t.trace:1: header: lines '0' is not a decimal integer in 1..2147483648");
  expect_bad("# mortonplan store trace v1 lines=4 entries=2 mask_bits=64 col_mask_bits=-1 latency=2 replacement=lru\n",
             "t.trace:1: header: mask_bits '64' is not a decimal integer in 0..63");
  expect_bad("# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=-2 latency=2 replacement=lru\n",
             "t.trace:1: header: col_mask_bits '-2' is not a decimal integer in -1..63");
  expect_bad("# mortonplan store trace v1 lines=4 entries=0x2 mask_bits=3 col_mask_bits=-1 latency=2 replacement=lru\n",
             "t.trace:1: header: entries '0x2' is not a decimal integer in 1..4294967295");
  expect_bad("# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=-1 latency=2 replacement=lfu\n",
             "t.trace:1: header: replacement 'lfu' is not a policy (expected lru, fifo or random)");
  expect_bad(
      "# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=-1 latency=2 replacement=lru x=1\n",
      "t.trace:1: header: unexpected text 'x=1'");
  expect_bad("# mortonplan store trace v1 lines=4 entries=2 mask_bits=3 col_mask_bits=-1 latency=2  replacement=lru\n",
             "t.trace:1: empty field in 'lines=4 entries=2 mask_bits=3 col_mask_b...' (fields are separated by single "
             "spaces)");
  expect_bad(std::string(kHeader) + "# seed=x\n",
             "t.trace:2: bad seed 'x' (expected '# seed=' and a decimal integer in 0..2^64-1)");
}

TEST(StoreTrace, BadRecordsAreOneLineNamingFileAndLine) {
  const std::string h = kHeader;
  expect_bad(h + "X 1 2\n", "t.trace:2: unknown op 'X' (expected U, C, N, L or I)");
  expect_bad(h + "# c\nUU 1 2 3\n", "t.trace:3: unknown op 'UU' (expected U, C, N, L or I)");
  expect_bad(h + "u 1 2 3\n", "t.trace:2: unknown op 'u' (expected U, C, N, L or I)");
  // Bad hex.
  expect_bad(h + "C 1g 2 0\n",
             "t.trace:2: bad hex number '1g' for <xy> (expected 1 to 16 lower-case hex digits, no 0x)");
  expect_bad(h + "C 1 A 0\n", "t.trace:2: bad hex number 'A' for <t> (expected 1 to 16 lower-case hex digits, no 0x)");
  expect_bad(h + "U 1 2 0x3\n",
             "t.trace:2: bad hex number '0x3' for <word> (expected 1 to 16 lower-case hex digits, no 0x)");
  expect_bad(h + "I 10000000000000000 0\n",
             "t.trace:2: bad hex number '10000000000000000' for <xy> (more than 16 digits)");
  expect_bad(h + "N 1 2 -1\n",
             "t.trace:2: bad hex number '-1' for <addr> (expected 1 to 16 lower-case hex digits, no 0x)");
  // Missing fields.
  expect_bad(h + "U 1 2\n", "t.trace:2: missing fields: 'U <xy> <t> <word>' has 3 after the op, found 2");
  expect_bad(h + "C\n", "t.trace:2: missing fields: 'C <xy> <t> <r>' has 3 after the op, found 0");
  expect_bad(h + "I 1\n", "t.trace:2: missing fields: 'I <xy> <t>' has 2 after the op, found 1");
  expect_bad(h + "L 1 2\n",
             "t.trace:2: missing fields: 'L <xy> <t> <n> <a0> ... <a(n-1)>' has at least 3 after the op, found 2");
  expect_bad(h + "L 1 2 2 5\n",
             "t.trace:2: missing fields: 'L <xy> <t> <n> <a0> ... <a(n-1)> with n = 2' has 5 after the op, found 4");
  // Line longer than a line.
  expect_bad(h + "L 1 2 3 1 2 3\n", "t.trace:2: L: 3 addresses exceed the 2 entries of a line");
  expect_bad(h + "L 1 2 ffffffffffffffff\n",
             "t.trace:2: L: 18446744073709551615 addresses exceed the 2 entries of a line");
  // Trailing garbage.
  expect_bad(h + "I 1 2 3\n", "t.trace:2: trailing text '3' after 'I <xy> <t>'");
  expect_bad(h + "C 1 2 0 junk\n", "t.trace:2: trailing text 'junk' after 'C <xy> <t> <r>'");
  expect_bad(h + "L 1 2 1 5 6\n", "t.trace:2: trailing text '6' after 'L <xy> <t> <n> <a0> ... <a(n-1)> with n = 1'");
  expect_bad(h + "N 1 2 3 \n", "t.trace:2: empty field in 'N 1 2 3 ' (fields are separated by single spaces)");
  expect_bad(h + "N 1  2 3\n", "t.trace:2: empty field in 'N 1  2 3' (fields are separated by single spaces)");
  expect_bad(h + "N 1 2 3\r\n",
             "t.trace:2: bad hex number '3\\x0d' for <addr> (expected 1 to 16 lower-case hex digits, no 0x)");
  // Values out of range.
  expect_bad(h + "C 1 2 3\n", "t.trace:2: C: result '3' is not a collision state (expected 0, 1 or 2)");
  expect_bad(h + "N 1 2 100000000000000\n", "t.trace:2: N: address '100000000000000' exceeds 56 bits");
  expect_bad(h + "L 1 2 1 ffffffff\n", "t.trace:2: L: address 'ffffffff' is not a node index (at most fffffffe)");
  // Empty lines.
  expect_bad(h + "I 1 2\n\nI 1 2\n", "t.trace:3: empty line (expected an instruction or a '#' comment)");
  // Binary junk.
  expect_bad(h + std::string("\0\1\2", 3) + "\n", "t.trace:2: unknown op '\\x00\\x01\\x02' (expected U, C, N, L or I)");
}

TEST_F(StoreTraceFile, ReadNamesTheFile) {
  const fs::path missing = file("missing.trace");
  EXPECT_THROWS_MESSAGE(StoreTrace::read(missing), InputError, missing.string() + ": cannot read (");
  EXPECT_THROWS_MESSAGE(StoreTrace::read(dir_), InputError, dir_.string() + ": cannot read (it is a directory)");
  std::ofstream(file("bad.trace"), std::ios::binary) << kHeader << "I 1 2\nQ\n";
  EXPECT_THROWS_MESSAGE(StoreTrace::read(file("bad.trace")), InputError,
                        ::testing::StrEq(file("bad.trace").string() + ":3: unknown op 'Q' (expected U, C, N, L or I)"));
  EXPECT_THROWS_MESSAGE(StoreTrace(cam_config(4, 2, Replacement::Lru)).write(file("no-such-dir/t.trace")), InputError,
                        "cannot write " + file("no-such-dir/t.trace").string() + " (");
}

}  // namespace
}  // namespace mortonplan
