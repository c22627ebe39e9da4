#include "mortonplan/memo/store_trace.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>
#include <utility>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/memo/config_error.hpp"

namespace mortonplan {

namespace {

constexpr std::string_view kMagic = "# mortonplan store trace v1";
constexpr std::string_view kSeedPrefix = "# seed=";
constexpr std::uint64_t kMaxNode = 0xffff'fffeULL;  // the largest node index (kNoNode - 1)

// ---- writing ---------------------------------------------------------------------------------------

void put_hex(std::string& out, std::uint64_t v) {
  std::array<char, 16> buf;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, 16);  // lower case, no prefix
  out.push_back(' ');
  out.append(buf.data(), r.ptr);
}

void put_header(std::string& out, const CamConfig& c) {
  out += kMagic;
  out += " lines=" + std::to_string(c.lines());
  out += " entries=" + std::to_string(c.entries_per_line());
  out += " mask_bits=" + std::to_string(c.mask_bits);
  out += " col_mask_bits=" + std::to_string(c.col_mask_bits);
  out += " latency=" + std::to_string(c.latency_cycles);
  out += " replacement=" + std::string(to_string(c.memo.replacement));
  out += "\n";
  out += kSeedPrefix;
  out += std::to_string(c.memo.seed);
  out += "\n";
}

void put_record(std::string& out, const StoreTrace& trace, const TraceRecord& r) {
  static constexpr char kLetter[] = {'U', 'C', 'N', 'L', 'I'};
  out.push_back(kLetter[std::size_t(r.op)]);
  put_hex(out, r.xy);
  put_hex(out, r.t);
  switch (r.op) {
    case TraceOp::Update:
    case TraceOp::Col:
    case TraceOp::Nn:
      put_hex(out, r.value);
      break;
    case TraceOp::Line:
      put_hex(out, r.count);
      for (const std::uint32_t a : trace.line_nodes(r)) put_hex(out, a);
      break;
    case TraceOp::Inval:
      break;
  }
  out.push_back('\n');
}

// ---- reading ---------------------------------------------------------------------------------------

/// At most 40 characters of the input, quoted; a byte outside printable ASCII as \xNN.
std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  for (const char ch : s.substr(0, kMax)) {
    const auto b = static_cast<unsigned char>(ch);
    if (b >= 0x20 && b < 0x7f) {
      out.push_back(ch);
    } else {
      out += "\\x";
      out.push_back(kHex[b >> 4]);
      out.push_back(kHex[b & 15]);
    }
  }
  return out + (s.size() > kMax ? "...'" : "'");
}

/// Parses the trace line by line.
class Parser {
 public:
  explicit Parser(std::string_view name) : name_(name) {}

  void line(std::string_view l) {
    ++line_no_;
    if (line_no_ == 1) return header(l);
    if (line_no_ == 2 && l.substr(0, kSeedPrefix.size()) == kSeedPrefix) return seed(l.substr(kSeedPrefix.size()));
    if (l.empty()) fail("empty line (expected an instruction or a '#' comment)");
    if (l.front() == '#') return;
    record(l);
  }

  StoreTrace finish() {
    if (line_no_ == 0) {
      line_no_ = 1;
      fail("empty file (expected the header '" + std::string(kMagic) + " lines=...')");
    }
    return std::move(trace_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(std::string(name_) + ":" + std::to_string(line_no_) + ": " + what);
  }

  // Splits l at single spaces into fields_; an empty field (two spaces, or a space at either end) fails.
  void split(std::string_view l) {
    fields_.clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t sp = l.find(' ', start);
      const std::string_view f = l.substr(start, sp == std::string_view::npos ? std::string_view::npos : sp - start);
      if (f.empty()) fail("empty field in " + quote(l) + " (fields are separated by single spaces)");
      fields_.push_back(f);
      if (sp == std::string_view::npos) break;
      start = sp + 1;
    }
  }

  // ---- header ----

  // The value of a header field "key=V", V a decimal integer in lo..hi.
  long long decimal(std::string_view field, std::string_view key, long long lo, long long hi) const {
    const std::string_view v = field.substr(key.size() + 1);
    long long x = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x, 10);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo || x > hi)
      fail("header: " + std::string(key) + " " + quote(v) + " is not a decimal integer in " + std::to_string(lo) +
           ".." + std::to_string(hi));
    return x;
  }

  void header(std::string_view l) {
    if (l.substr(0, kMagic.size()) != kMagic || (l.size() > kMagic.size() && l[kMagic.size()] != ' ')) {
      if (l.substr(0, 25) == kMagic.substr(0, 25))
        fail("unsupported store trace version in " + quote(l) + " (expected v1)");
      fail("not a store trace header: " + quote(l) + " (expected '" + std::string(kMagic) + " lines=...')");
    }
    fields_.clear();
    if (l.size() > kMagic.size()) split(l.substr(kMagic.size() + 1));
    static constexpr std::array<std::string_view, 6> kKeys = {"lines",         "entries", "mask_bits",
                                                              "col_mask_bits", "latency", "replacement"};
    for (std::size_t i = 0; i < kKeys.size(); ++i) {
      const std::string want = std::string(kKeys[i]) + "=";
      if (i >= fields_.size())
        fail("header: missing " + want +
             " (expected the keys lines, entries, mask_bits, col_mask_bits, latency, "
             "replacement in that order)");
      if (fields_[i].substr(0, want.size()) != want)
        fail("header: expected " + want + ", found " + quote(fields_[i]) +
             " (keys: lines, entries, mask_bits, col_mask_bits, latency, replacement in that order)");
    }
    if (fields_.size() > kKeys.size()) fail("header: unexpected text " + quote(fields_[kKeys.size()]));
    const auto lines = std::uint64_t(decimal(fields_[0], "lines", 1, 1LL << 31));
    const auto entries = std::uint64_t(decimal(fields_[1], "entries", 1, 0xffff'ffffLL));
    const int mask = int(decimal(fields_[2], "mask_bits", 0, 63));
    const int col = int(decimal(fields_[3], "col_mask_bits", -1, 63));
    const auto latency = std::uint32_t(decimal(fields_[4], "latency", 0, 0xffff'ffffLL));
    const std::string_view rep = fields_[5].substr(std::string_view("replacement=").size());
    const std::optional<Replacement> r = find_choice(kReplacementChoices, rep);
    if (!r) fail("header: replacement " + quote(rep) + " is not a policy (expected lru, fifo or random)");
    if (lines * entries > std::numeric_limits<std::size_t>::max() / 8)
      fail("header: lines=" + std::to_string(lines) + " x entries=" + std::to_string(entries) +
           " is too large a store");
    CamConfig c;
    c.memo.entries_per_line = std::size_t(entries);
    c.memo.entry_bytes = 8;
    c.memo.capacity_bytes = std::size_t(lines * entries * 8);
    c.memo.replacement = *r;
    c.mask_bits = mask;
    c.col_mask_bits = col;
    c.latency_cycles = latency;
    try {
      CamStore::check(c);
    } catch (const ConfigError& e) {
      fail("header: " + std::string(e.what()));
    }
    entries_ = entries;
    trace_.set_config(c);
  }

  void seed(std::string_view v) {
    std::uint64_t s = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), s, 10);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
      fail("bad seed " + quote(v) + " (expected '# seed=' and a decimal integer in 0..2^64-1)");
    CamConfig c = trace_.config();
    c.memo.seed = s;
    trace_.set_config(c);
  }

  // ---- records ----

  std::uint64_t hex(std::size_t i, std::string_view what) const {
    const std::string_view f = fields_[i];
    if (f.size() > 16) fail("bad hex number " + quote(f) + " for " + std::string(what) + " (more than 16 digits)");
    std::uint64_t v = 0;
    for (const char ch : f) {
      int d;
      if (ch >= '0' && ch <= '9') {
        d = ch - '0';
      } else if (ch >= 'a' && ch <= 'f') {
        d = ch - 'a' + 10;
      } else {
        fail("bad hex number " + quote(f) + " for " + std::string(what) +
             " (expected 1 to 16 lower-case hex digits, no 0x)");
      }
      v = (v << 4) | std::uint64_t(d);
    }
    return v;
  }

  // The op's fixed fields: exactly `n` after the op letter.
  void expect_fields(std::size_t n, std::string_view form) const {
    if (fields_.size() < n + 1)
      fail("missing fields: '" + std::string(form) + "'" + " has " + std::to_string(n) + " after the op, found " +
           std::to_string(fields_.size() - 1));
    if (fields_.size() > n + 1) fail("trailing text " + quote(fields_[n + 1]) + " after '" + std::string(form) + "'");
  }

  void record(std::string_view l) {
    split(l);
    const std::string_view op = fields_[0];
    if (op.size() != 1 || std::strchr("UCNLI", op.front()) == nullptr)
      fail("unknown op " + quote(op) + " (expected U, C, N, L or I)");
    switch (op.front()) {
      case 'U': {
        expect_fields(3, "U <xy> <t> <word>");
        trace_.append_update(hex(1, "<xy>"), hex(2, "<t>"), hex(3, "<word>"));
        break;
      }
      case 'C': {
        expect_fields(3, "C <xy> <t> <r>");
        const std::uint64_t r = hex(3, "<r>");
        if (r > 2) fail("C: result " + quote(fields_[3]) + " is not a collision state (expected 0, 1 or 2)");
        trace_.append_col(hex(1, "<xy>"), hex(2, "<t>"), r);
        break;
      }
      case 'N': {
        expect_fields(3, "N <xy> <t> <addr>");
        const std::uint64_t a = hex(3, "<addr>");
        if (a > CamStore::kNoAddress) fail("N: address " + quote(fields_[3]) + " exceeds 56 bits");
        trace_.append_nn(hex(1, "<xy>"), hex(2, "<t>"), a);
        break;
      }
      case 'L': {
        if (fields_.size() < 4)
          fail("missing fields: 'L <xy> <t> <n> <a0> ... <a(n-1)>' has at least 3 after the op, found " +
               std::to_string(fields_.size() - 1));
        const std::uint64_t n = hex(3, "<n>");
        if (n > entries_)
          fail("L: " + std::to_string(n) + " addresses exceed the " + std::to_string(entries_) + " entries of a line");
        const std::string form = "L <xy> <t> <n> <a0> ... <a(n-1)> with n = " + std::to_string(n);
        expect_fields(3 + std::size_t(n), form);
        nodes_.clear();
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint64_t a = hex(4 + i, "an address");
          if (a > kMaxNode) fail("L: address " + quote(fields_[4 + i]) + " is not a node index (at most fffffffe)");
          nodes_.push_back(std::uint32_t(a));
        }
        trace_.append_line(hex(1, "<xy>"), hex(2, "<t>"), nodes_);
        break;
      }
      default: {  // 'I'
        expect_fields(2, "I <xy> <t>");
        trace_.append_inval(hex(1, "<xy>"), hex(2, "<t>"));
        break;
      }
    }
  }

  std::string_view name_;
  std::size_t line_no_ = 0;
  std::uint64_t entries_ = 0;
  std::vector<std::string_view> fields_;
  std::vector<std::uint32_t> nodes_;
  StoreTrace trace_;
};

bool same_config(const CamConfig& a, const CamConfig& b) {
  return a.lines() == b.lines() && a.entries_per_line() == b.entries_per_line() && a.mask_bits == b.mask_bits &&
         a.col_mask_bits == b.col_mask_bits && a.latency_cycles == b.latency_cycles &&
         a.memo.replacement == b.memo.replacement && a.memo.seed == b.memo.seed;
}

}  // namespace

// ---- recording -------------------------------------------------------------------------------------

void StoreTrace::append_update(std::uint64_t xy, std::uint64_t t, std::uint64_t word) {
  records_.push_back({xy, t, word, 0, TraceOp::Update});
}

void StoreTrace::append_col(std::uint64_t xy, std::uint64_t t, std::uint64_t result) {
  records_.push_back({xy, t, result, 0, TraceOp::Col});
}

void StoreTrace::append_nn(std::uint64_t xy, std::uint64_t t, std::uint64_t address) {
  records_.push_back({xy, t, address, 0, TraceOp::Nn});
}

void StoreTrace::append_line(std::uint64_t xy, std::uint64_t t, std::span<const std::uint32_t> nodes) {
  records_.push_back({xy, t, addresses_.size(), std::uint32_t(nodes.size()), TraceOp::Line});
  addresses_.insert(addresses_.end(), nodes.begin(), nodes.end());
}

void StoreTrace::append_inval(std::uint64_t xy, std::uint64_t t) { records_.push_back({xy, t, 0, 0, TraceOp::Inval}); }

CamCounts StoreTrace::counts() const {
  CamCounts c;
  for (const TraceRecord& r : records_) {
    switch (r.op) {
      case TraceOp::Update:
        ++c.update;
        break;
      case TraceOp::Col:
        ++c.col;
        break;
      case TraceOp::Nn:
        ++c.nn;
        break;
      case TraceOp::Line:
        ++c.line;
        break;
      case TraceOp::Inval:
        ++c.inval;
        break;
    }
  }
  return c;
}

void StoreTrace::clear() {
  records_.clear();
  addresses_.clear();
}

bool StoreTrace::operator==(const StoreTrace& other) const {
  return same_config(config_, other.config_) && records_ == other.records_ && addresses_ == other.addresses_;
}

// ---- the file --------------------------------------------------------------------------------------

std::string StoreTrace::to_text() const {
  std::string out;
  put_header(out, config_);
  for (const TraceRecord& r : records_) put_record(out, *this, r);
  return out;
}

void StoreTrace::write(const std::filesystem::path& file) const {
  OutputFile f(file, "");  // whole or not at all
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::string buf;
  buf.reserve(kChunk + 512);
  put_header(buf, config_);
  for (const TraceRecord& r : records_) {
    put_record(buf, *this, r);
    if (buf.size() >= kChunk) {
      f.write(buf);
      buf.clear();
    }
  }
  f.write(buf);
  f.commit();
}

StoreTrace StoreTrace::parse(std::string_view text, std::string_view name) {
  Parser p(name);
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      p.line(text.substr(start));
      break;
    }
    p.line(text.substr(start, nl - start));
    start = nl + 1;
  }
  return p.finish();
}

StoreTrace StoreTrace::read(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(name + ": cannot read (it is a directory)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot read (" + std::strerror(errno) + ")");
  Parser p(name);
  for (std::string l; std::getline(in, l);) p.line(l);
  if (in.bad()) throw InputError(name + ": cannot read (a read error)");
  return p.finish();
}

// ---- replay ----------------------------------------------------------------------------------------

std::optional<std::size_t> replay(const StoreTrace& trace, CamStore& cam) {
  std::vector<std::uint32_t> buf(cam.config().entries_per_line());
  const std::vector<TraceRecord>& rs = trace.records();
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const TraceRecord& r = rs[i];
    bool same = true;
    switch (r.op) {
      case TraceOp::Update:
        cam.morton_update(r.xy, r.t, r.value);
        break;
      case TraceOp::Col:
        same = cam.morton_col(r.xy, r.t) == r.value;
        break;
      case TraceOp::Nn:
        same = cam.morton_nn(r.xy, r.t) == r.value;
        break;
      case TraceOp::Line: {
        const std::size_t n = cam.morton_line(r.xy, r.t, buf);
        const std::span<const std::uint32_t> want = trace.line_nodes(r);
        same = n == want.size() && std::equal(want.begin(), want.end(), buf.begin());
        break;
      }
      case TraceOp::Inval:
        cam.morton_inval(r.xy, r.t);
        break;
    }
    if (!same) return i;
  }
  return std::nullopt;
}

}  // namespace mortonplan
