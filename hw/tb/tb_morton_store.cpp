// Verilator testbench of hw/rtl/morton_store.sv against the C++ model (CamStore,
// include/mortonplan/memo/cam_store.hpp): every response's value and the cycle it arrives in.
//
//   tb_morton_store_<config> --trace FILE [--serial] [--stall P] [--seed S]
//       replays a store trace (`mortonplan plan --planner rrt-morton --store cam --trace-store FILE`,
//       docs/hardware.md "Store traces") and compares every response with the answer the model gave
//       when the trace was recorded; the trace's configuration must be the one this binary was
//       built for.
//   tb_morton_store_<config> --random N [--seed S] [--serial] [--stall P] [--cells C]
//       co-simulation: N random instructions on C cells (default 3 x lines, so that lines are evicted,
//       fill up and are invalidated), each also executed on a CamStore of the same configuration.
//
// Timing: by default one request per cycle (back to back); each response must arrive exactly LATENCY
// cycles after its request was accepted. --serial issues a request only when the previous response
// arrives, as the model charges them: the run then takes exactly N * LATENCY cycles, the model's
// cycles(). --stall P holds resp_ready low with probability P per cycle: values and order are checked,
// and the latency of a response not held back.
// Exit status: 0 all equal, 1 a difference (the first is printed with the instruction's index), 2 bad
// usage or input. The configuration comes from the build (-D TB_* and the same -G parameters).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "Vmorton_store.h"
#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "verilated.h"

namespace {

using mortonplan::CamStore;

constexpr int kLines = TB_LINES;
constexpr int kEntries = TB_ENTRIES;
constexpr int kMaskBits = TB_MASK_BITS;
constexpr int kColMaskBits = TB_COL_MASK_BITS;
constexpr int kLatency = TB_LATENCY;

// The RTL's opcodes (OP_* in morton_store.sv), in the order of mortonplan::TraceOp.
enum Op : std::uint8_t { kUpdate = 0, kCol = 1, kNn = 2, kLine = 3, kInval = 4 };
static_assert(std::uint8_t(mortonplan::TraceOp::Update) == kUpdate && std::uint8_t(mortonplan::TraceOp::Col) == kCol &&
              std::uint8_t(mortonplan::TraceOp::Nn) == kNn && std::uint8_t(mortonplan::TraceOp::Line) == kLine &&
              std::uint8_t(mortonplan::TraceOp::Inval) == kInval);
const char* const kOpNames[] = {"update", "col", "nn", "line", "inval"};

struct Instr {
  Op op;
  std::uint64_t xy, t, word;
};
struct Answer {
  std::uint64_t value = 0;          // col: the state; nn: the address
  std::vector<std::uint64_t> line;  // line: the addresses, newest first
};

mortonplan::CamConfig model_config() {
  mortonplan::CamConfig c;
  c.memo.capacity_bytes = std::size_t(kLines) * kEntries * 8;
  c.memo.entries_per_line = kEntries;
  c.memo.entry_bytes = 8;
  c.memo.replacement = mortonplan::Replacement::Lru;
  c.mask_bits = kMaskBits;
  c.col_mask_bits = kColMaskBits;
  c.latency_cycles = kLatency;
  return c;
}

/// The model's answer to one instruction.
Answer run_model(CamStore& cam, const Instr& in) {
  Answer a;
  switch (in.op) {
    case kUpdate:
      cam.morton_update(in.xy, in.t, in.word);
      break;
    case kCol:
      a.value = cam.morton_col(in.xy, in.t);
      break;
    case kNn:
      a.value = cam.morton_nn(in.xy, in.t);
      break;
    case kLine: {
      std::vector<std::uint32_t> buf(kEntries);
      const std::size_t n = cam.morton_line(in.xy, in.t, buf);
      for (std::size_t i = 0; i < n; ++i) a.line.push_back(buf[i]);
      break;
    }
    case kInval:
      cam.morton_inval(in.xy, in.t);
      break;
  }
  return a;
}

struct Options {
  std::string trace;
  long long random = 0;
  std::uint64_t seed = 1;
  bool serial = false;
  double stall = 0.0;
  long long cells = 3LL * kLines;
};

[[noreturn]] void usage(const std::string& what) {
  std::fprintf(stderr, "tb_morton_store: %s\n", what.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + ": expected a value");
      return argv[++i];
    };
    try {
      if (a == "--trace") {
        o.trace = value();
      } else if (a == "--random") {
        o.random = std::stoll(value());
      } else if (a == "--seed") {
        o.seed = std::stoull(value());
      } else if (a == "--serial") {
        o.serial = true;
      } else if (a == "--stall") {
        o.stall = std::stod(value());
      } else if (a == "--cells") {
        o.cells = std::stoll(value());
      } else if (a.rfind("+verilator", 0) == 0) {
        continue;
      } else {
        usage(a + ": unknown argument (expected --trace FILE or --random N, --serial, --stall P, --seed S)");
      }
    } catch (const std::logic_error&) {
      usage(a + ": not a number");
    }
  }
  if (o.trace.empty() == (o.random <= 0)) usage("expected exactly one of --trace FILE and --random N (N >= 1)");
  if (!(o.stall >= 0.0 && o.stall < 1.0)) usage("--stall: expected a probability in [0, 1)");
  if (o.cells < 1) usage("--cells: expected >= 1");
  return o;
}

/// The instruction stream: from a trace (answers recorded) or random (answers from the model, computed
/// as the stream is made: the model runs ahead of the RTL, in the same order).
struct Stream {
  std::vector<Instr> instrs;
  std::vector<Answer> answers;
};

Stream from_trace(const std::string& file) {
  const mortonplan::StoreTrace trace = mortonplan::StoreTrace::read(file);
  const mortonplan::CamConfig& c = trace.config();
  if (c.lines() != std::size_t(kLines) || c.entries_per_line() != std::size_t(kEntries) || c.mask_bits != kMaskBits ||
      c.col_mask_bits != kColMaskBits || c.latency_cycles != std::uint32_t(kLatency) ||
      c.memo.replacement != mortonplan::Replacement::Lru)
    usage(file + ": recorded with lines=" + std::to_string(c.lines()) +
          " entries=" + std::to_string(c.entries_per_line()) + " mask_bits=" + std::to_string(c.mask_bits) +
          " col_mask_bits=" + std::to_string(c.col_mask_bits) + " latency=" + std::to_string(c.latency_cycles) +
          ", this testbench is built for lines=" + std::to_string(kLines) + " entries=" + std::to_string(kEntries) +
          " mask_bits=" + std::to_string(kMaskBits) + " col_mask_bits=" + std::to_string(kColMaskBits) +
          " latency=" + std::to_string(kLatency) + " (LRU)");
  Stream s;
  s.instrs.reserve(trace.size());
  s.answers.reserve(trace.size());
  for (const mortonplan::TraceRecord& r : trace.records()) {
    const Op op = static_cast<Op>(r.op);
    Instr in{op, r.xy, r.t, op == kUpdate ? r.value : 0};
    Answer a;
    if (op == kCol || op == kNn) a.value = r.value;
    for (std::uint32_t node : trace.line_nodes(r)) a.line.push_back(node);
    s.instrs.push_back(in);
    s.answers.push_back(std::move(a));
  }
  return s;
}

Stream random_stream(const Options& o) {
  std::mt19937_64 rng(o.seed);
  // Cells: random 21-bit coordinates; an instruction offsets them within the cell's low bits (below the
  // mask, interleaved: a third of its bits per axis), so that it addresses the same cell through
  // different operands.
  struct Base {
    std::uint32_t x, y, t;
  };
  std::vector<Base> cells(std::size_t(o.cells));
  for (Base& b : cells)
    b = {std::uint32_t(rng()) & 0x1fffff, std::uint32_t(rng()) & 0x1fffff, std::uint32_t(rng()) & 0x1fffff};
  // Offsets stay below the finer of the two masks, so that they address the same node and collision cells.
  constexpr int kMinMask = (kColMaskBits >= 0 && kColMaskBits < kMaskBits) ? kColMaskBits : kMaskBits;
  const int low = kMinMask / 3;
  const std::uint32_t low_mask = low > 0 ? (1u << low) - 1 : 0;
  CamStore cam(model_config());
  Stream s;
  for (long long i = 0; i < o.random; ++i) {
    const Base& b = cells[rng() % cells.size()];
    const std::uint32_t x = (b.x & ~low_mask) | (std::uint32_t(rng()) & low_mask);
    const std::uint32_t y = (b.y & ~low_mask) | (std::uint32_t(rng()) & low_mask);
    const std::uint32_t t = (b.t & ~low_mask) | (std::uint32_t(rng()) & low_mask);
    // Bits above 21 per axis must be ignored.
    const std::uint64_t xy =
        CamStore::pack_xy(x | (std::uint32_t(rng() % 4) << 21), y | (std::uint32_t(rng() % 4) << 21));
    const std::uint64_t tt = std::uint64_t(t) | ((rng() % 4) << 40);
    const unsigned pick = unsigned(rng() % 100);
    Instr in{};
    in.xy = xy;
    in.t = tt;
    if (pick < 45) {
      in.op = kUpdate;
      const unsigned kind = unsigned(rng() % 10);
      const std::uint64_t state_byte = kind < 4 ? 0 : (kind < 8 ? 1 : rng() % 256);
      std::uint64_t addr;
      if (kind % 3 == 0)
        addr = CamStore::kNoAddress;  // a state-only entry
      else if (kind == 7)
        addr = 0xffffffffULL + (rng() % 1000);  // not a node index: stored as no address
      else
        addr = rng() % 100000;
      in.word = (state_byte << 56) | addr;
    } else if (pick < 60) {
      in.op = kCol;
    } else if (pick < 75) {
      in.op = kNn;
    } else if (pick < 90) {
      in.op = kLine;
    } else {
      in.op = kInval;
    }
    s.answers.push_back(run_model(cam, in));
    s.instrs.push_back(in);
  }
  const mortonplan::MemoStats st = cam.stats();
  std::printf("tb_morton_store: model: %llu evictions, %llu invalidations, occupancy %zu of %zu lines\n",
              (unsigned long long)st.evictions, (unsigned long long)st.invalidations, std::size_t(st.occupancy),
              std::size_t(kLines));
  if (o.random >= 100 * kLines && (st.evictions == 0 || st.invalidations == 0))
    usage("the random stream evicted or invalidated nothing: widen --cells");
  return s;
}

class Dut {
 public:
  explicit Dut(VerilatedContext* ctx) : m_(std::make_unique<Vmorton_store>(ctx)) {
    m_->clk = 0;
    m_->rst_n = 0;
    m_->req_valid = 0;
    m_->resp_ready = 1;
    m_->eval();
    tick();
    tick();
    m_->rst_n = 1;
    m_->eval();
  }
  Vmorton_store& m() { return *m_; }
  /// One rising and one falling edge.
  void tick() {
    m_->clk = 1;
    m_->eval();
    m_->clk = 0;
    m_->eval();
    ++cycle_;
  }
  std::uint64_t cycle() const { return cycle_; }

  std::vector<std::uint64_t> line() const {
    std::vector<std::uint64_t> out;
    for (unsigned k = 0; k < m_->resp_count && k < unsigned(kEntries); ++k) {
      std::uint64_t a = 0;
      for (int b = 0; b < 56; ++b) {
        const int bit = 56 * int(k) + b;
        if ((line_word(bit / 32) >> (bit % 32)) & 1u) a |= std::uint64_t{1} << b;
      }
      out.push_back(a);
    }
    return out;
  }

 private:
  /// 32-bit word i of a Verilator signal: an integer up to 64 bits, a VlWide above.
  template <class T>
  static std::uint32_t word_of(const T& v, int i) {
    if constexpr (std::is_integral_v<T>) {
      return std::uint32_t(std::uint64_t(v) >> (32 * i));
    } else {
      return v[i];
    }
  }
  std::uint32_t line_word(int i) const { return word_of(m_->resp_line, i); }
  std::unique_ptr<Vmorton_store> m_;
  std::uint64_t cycle_ = 0;
};

std::string hex(std::uint64_t v) {
  char b[32];
  std::snprintf(b, sizeof b, "%llx", (unsigned long long)v);
  return b;
}

std::string line_text(const std::vector<std::uint64_t>& l) {
  std::string s = "[";
  for (std::size_t i = 0; i < l.size(); ++i) s += (i ? " " : "") + hex(l[i]);
  return s + "]";
}

int run(const Options& o, const Stream& s, VerilatedContext* ctx) {
  Dut dut(ctx);
  std::mt19937_64 rng(o.seed ^ 0x5eed);
  struct Pending {
    std::size_t index;
    std::uint64_t accepted;  // cycle
    bool held = false;       // a stall happened while it was in flight
  };
  std::deque<Pending> pending;
  std::size_t next = 0, done = 0;
  const std::uint64_t start = dut.cycle();
  std::uint64_t stalls = 0, last_response = start;
  const std::uint64_t limit = start + std::uint64_t(s.instrs.size() + 10) * (kLatency + 1) * (o.stall > 0 ? 20 : 1);
  while (done < s.instrs.size()) {
    if (dut.cycle() > limit) {
      std::fprintf(stderr, "tb_morton_store: no progress: %zu of %zu responses by cycle %llu\n", done, s.instrs.size(),
                   (unsigned long long)dut.cycle());
      return 1;
    }
    Vmorton_store& m = dut.m();
    const bool offer =
        next < s.instrs.size() && (!o.serial || pending.empty() || (pending.size() == 1 && m.resp_valid));
    m.req_valid = offer;
    if (offer) {
      const Instr& in = s.instrs[next];
      m.req_op = in.op;
      m.req_xy = in.xy;
      m.req_t = in.t;
      m.req_word = in.word;
    }
    m.resp_ready = !(o.stall > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < o.stall);
    m.eval();
    // The response of this cycle.
    if (m.resp_valid && m.resp_ready) {
      if (pending.empty()) {
        std::fprintf(stderr, "tb_morton_store: a response at cycle %llu without a request\n",
                     (unsigned long long)dut.cycle());
        return 1;
      }
      const Pending p = pending.front();
      pending.pop_front();
      const Instr& in = s.instrs[p.index];
      const Answer& want = s.answers[p.index];
      std::string diff;
      if (m.resp_op != in.op) diff = "op " + std::to_string(m.resp_op);
      if (in.op == kCol || in.op == kNn) {
        if (m.resp_value != want.value) diff = "value " + hex(m.resp_value) + ", the model's " + hex(want.value);
      } else if (in.op == kLine) {
        const std::vector<std::uint64_t> got = dut.line();
        if (got != want.line) diff = "line " + line_text(got) + ", the model's " + line_text(want.line);
      }
      const std::uint64_t latency = dut.cycle() - p.accepted;
      if (!p.held && latency != std::uint64_t(kLatency))
        diff += (diff.empty() ? "" : "; ") + std::string("latency ") + std::to_string(latency) + " cycles";
      if (p.held && latency < std::uint64_t(kLatency))
        diff += (diff.empty() ? "" : "; ") + std::string("latency ") + std::to_string(latency) + " cycles";
      if (!diff.empty()) {
        std::fprintf(stderr, "tb_morton_store: instruction %zu (%s xy=%s t=%s word=%s) at cycle %llu: %s\n", p.index,
                     kOpNames[in.op], hex(in.xy).c_str(), hex(in.t).c_str(), hex(in.word).c_str(),
                     (unsigned long long)dut.cycle(), diff.c_str());
        return 1;
      }
      ++done;
      last_response = dut.cycle();
    }
    if (m.resp_valid && !m.resp_ready) {
      ++stalls;
      for (Pending& p : pending) p.held = true;
    }
    const bool accepted = m.req_valid && m.req_ready;
    if (accepted) pending.push_back({next++, dut.cycle()});
    dut.tick();
    if (ctx->gotError() || ctx->gotFinish()) {
      std::fprintf(stderr, "tb_morton_store: an RTL assertion failed at cycle %llu\n", (unsigned long long)dut.cycle());
      return 1;
    }
  }
  // From the cycle the first request is offered to the cycle the last response is taken.
  const std::uint64_t cycles = last_response - start;
  std::printf("tb_morton_store: %zu instructions, every response equal, %llu cycles (%s%s), %llu stalled cycles\n",
              s.instrs.size(), (unsigned long long)cycles, o.serial ? "serial" : "back to back",
              o.stall > 0 ? ", with stalls" : "", (unsigned long long)stalls);
  if (o.serial && o.stall == 0 && cycles != s.instrs.size() * std::uint64_t(kLatency)) {
    std::fprintf(stderr, "tb_morton_store: serial run took %llu cycles, the model charges %llu\n",
                 (unsigned long long)cycles, (unsigned long long)(s.instrs.size() * std::uint64_t(kLatency)));
    return 1;
  }
  if (!o.serial && o.stall == 0 && cycles != s.instrs.size() + std::uint64_t(kLatency) - 1) {
    std::fprintf(stderr, "tb_morton_store: back-to-back run took %llu cycles, expected %llu (one per cycle)\n",
                 (unsigned long long)cycles, (unsigned long long)(s.instrs.size() + kLatency - 1));
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto ctx = std::make_unique<VerilatedContext>();
  ctx->commandArgs(argc, argv);
  ctx->fatalOnError(false);
  const Options o = parse(argc, argv);
  std::printf("tb_morton_store: lines=%d entries=%d mask_bits=%d col_mask_bits=%d latency=%d\n", kLines, kEntries,
              kMaskBits, kColMaskBits, kLatency);
  Stream s;
  try {
    s = o.trace.empty() ? random_stream(o) : from_trace(o.trace);
  } catch (const mortonplan::InputError& e) {
    usage(e.what());
  }
  if (s.instrs.empty()) usage("no instructions");
  return run(o, s, ctx.get());
}
