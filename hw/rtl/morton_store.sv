// The Morton store as RTL: a fully associative CAM of LINES lines, each tagged with a masked Morton
// code (a cell) and holding ENTRIES 64-bit entry words, driven by the five instructions of the C++
// model (include/mortonplan/memo/cam_store.hpp, whose semantics this design follows exactly, for
// LRU replacement; docs/hardware.md, "RTL"):
//   OP_UPDATE <x|y>, <t>, <word>   writes an entry word (node cell, or collision cell for a
//                                  state-only word whose address is not a node index)
//   OP_COL    <x|y>, <t>           -> the collision cell's state (0 no collision, 1 collision, 2 miss)
//   OP_NN     <x|y>, <t>           -> the node cell's newest node address, or all-ones (56 bits)
//   OP_LINE   <x|y>, <t>           -> every node address of the node cell's line, newest first
//   OP_INVAL  <x|y>, <t>           drops the collision cell's line
// Operands: x|y packs x in bits 0..31 and y in bits 32..63; x, y and t are quantized coordinates of
// which the low 21 bits are used. The store interleaves them (x bit 0, y bit 1, t bit 2, ...) into a
// 63-bit Morton code and clears its MASK_BITS low bits (COL_MASK_BITS for collision cells when >= 0,
// which also sets bit 63 to keep them apart from node cells).
//
// Pipeline (one request per cycle, valid/ready on both sides, responses in order):
//   stage 1, the cycle a request is accepted: operands -> cell; the tag match against every line;
//            the replacement state (valid bits, tags, LRU ranks) is updated at the end of the cycle:
//            a reference moves the line to most recently used, a write miss takes the lowest free
//            line or else the least recently used one, an invalidation frees the line;
//   stage 2: the line's data (ENTRIES words, a ring buffer from its oldest entry) is read, the answer
//            computed and, for an update, the line written back (a full line overwrites its oldest
//            entry);
//   then LATENCY - 2 delay stages: the response is valid exactly LATENCY cycles after the request was
//   accepted (when resp_ready has not held it back). Every request gets a response (UPDATE and INVAL
//   an acknowledgement), so the timing is the same for each instruction: LATENCY cycles, the model's
//   latency_cycles.
// A request that follows another in the next cycle sees its effects: the replacement state of stage 1
// is written at the end of the accepting cycle, and the data of stage 2 at the end of the next, before
// the following request reads it in its own stage 2. A stalled pipeline (resp_valid && !resp_ready)
// holds every stage and accepts nothing; nothing is executed twice.
//
// The data array is one LINES x (ENTRIES * 64)-bit memory with one line-wide read and one line-wide
// write port (an SRAM macro in a real design; synthesis keeps it as a memory). Tags, valid bits, LRU
// ranks and the per-line counts are registers (the CAM proper).
module morton_store #(
    parameter int LINES = 512,         // lines (paper: 32 KB / 64 B = 512)
    parameter int ENTRIES = 8,         // entry words per line (paper: 8)
    parameter int MASK_BITS = 18,      // k: low Morton bits cleared for a node cell (paper: 18)
    parameter int COL_MASK_BITS = -1,  // collision cells: -1 = the node cells, else 0..63
    // Stored tag bits: the cell's bits 63 .. 64 - TAG_W. The default keeps every bit a cell can have
    // set (the low MIN_MASK bits are always zero).
    parameter int TAG_W = 64 - ((COL_MASK_BITS >= 0 && COL_MASK_BITS < MASK_BITS) ? COL_MASK_BITS : MASK_BITS),
    parameter int LATENCY = 2          // cycles from acceptance to response, >= 2
) (
    input logic clk,
    input logic rst_n,  // synchronous, active low: an empty store

    input  logic        req_valid,
    output logic        req_ready,
    input  logic [ 2:0] req_op,
    /* verilator lint_off UNUSEDSIGNAL */  // the CAM uses the low 21 bits of each axis
    input  logic [63:0] req_xy,
    input  logic [63:0] req_t,
    /* verilator lint_on UNUSEDSIGNAL */
    input  logic [63:0] req_word,  // OP_UPDATE only

    output logic                    resp_valid,
    input  logic                    resp_ready,
    output logic [             2:0] resp_op,
    output logic [            63:0] resp_value,  // OP_COL: the state; OP_NN: the address; else 0
    output logic [             7:0] resp_count,  // OP_LINE: addresses in resp_line
    output logic [ENTRIES*56-1:0]   resp_line    // OP_LINE: address k in bits 56k+55 .. 56k, newest first
);
  localparam logic [2:0] OP_UPDATE = 3'd0, OP_COL = 3'd1, OP_NN = 3'd2, OP_LINE = 3'd3, OP_INVAL = 3'd4;
  localparam logic [55:0] NO_ADDRESS = {56{1'b1}};
  localparam int MIN_MASK = (COL_MASK_BITS >= 0 && COL_MASK_BITS < MASK_BITS) ? COL_MASK_BITS : MASK_BITS;
  localparam int SW = (LINES > 1) ? $clog2(LINES) : 1;  // slot index / LRU rank width
  localparam int EW = (ENTRIES > 1) ? $clog2(ENTRIES) : 1;  // ring index width
  localparam int CW = $clog2(ENTRIES + 1);  // entry count width
  localparam int VW = $clog2(LINES + 1);  // valid line count width
  localparam int LW = ENTRIES * 64;  // line width

  // ---- elaboration checks ------------------------------------------------------------------------
  initial begin
    if (LINES < 1 || ENTRIES < 1 || ENTRIES > 255) $fatal(1, "morton_store: LINES >= 1, 1 <= ENTRIES <= 255");
    if (MASK_BITS < 0 || MASK_BITS > 63 || COL_MASK_BITS < -1 || COL_MASK_BITS > 63)
      $fatal(1, "morton_store: MASK_BITS in 0..63, COL_MASK_BITS in -1..63");
    if (TAG_W < 64 - MIN_MASK || TAG_W > 64) $fatal(1, "morton_store: TAG_W must hold bits 63..MIN_MASK");
    if (LATENCY < 2) $fatal(1, "morton_store: LATENCY >= 2");
  end

  // ---- operands -> cell (stage 1, combinational) --------------------------------------------------
  function automatic logic [62:0] interleave(input logic [20:0] x, input logic [20:0] y, input logic [20:0] t);
    logic [62:0] c;
    for (int i = 0; i < 21; i++) begin
      c[3*i]   = x[i];
      c[3*i+1] = y[i];
      c[3*i+2] = t[i];
    end
    interleave = c;
  endfunction

  function automatic logic [63:0] cell_of(input logic [62:0] code, input int mask, input logic col_flag);
    logic [63:0] c;
    c = {1'b0, code};
    for (int i = 0; i < 64; i++) if (i < mask) c[i] = 1'b0;
    c[63] = col_flag;
    cell_of = c;
  endfunction

  logic [62:0] code;
  logic [63:0] node_cell, col_cell;
  /* verilator lint_off UNUSEDSIGNAL */  // the low MIN_MASK bits are zero: the tag stores the rest
  logic [63:0] req_cell;
  /* verilator lint_on UNUSEDSIGNAL */
  logic [7:0] word_state;
  logic [55:0] word_addr;
  logic [63:0] word_canon;
  assign code = interleave(req_xy[20:0], req_xy[52:32], req_t[20:0]);
  assign node_cell = cell_of(code, MASK_BITS, 1'b0);
  assign col_cell = (COL_MASK_BITS < 0) ? node_cell : cell_of(code, COL_MASK_BITS, 1'b1);
  // The model's canonical entry word: state byte 0 or 1 kept, any other byte is 2 (unknown); an address
  // that is not a node index (>= 2^32 - 1) becomes the all-ones "no address".
  assign word_state = (req_word[63:56] == 8'd0) ? 8'd0 : ((req_word[63:56] == 8'd1) ? 8'd1 : 8'd2);
  assign word_addr = (req_word[55:0] >= 56'h0000_00ff_ffff_ff) ? NO_ADDRESS : req_word[55:0];
  assign word_canon = {word_state, word_addr};
  always_comb begin
    unique case (req_op)
      OP_UPDATE: req_cell = (word_addr == NO_ADDRESS) ? col_cell : node_cell;
      OP_NN, OP_LINE: req_cell = node_cell;
      default: req_cell = col_cell;  // OP_COL, OP_INVAL
    endcase
  end

  // ---- the CAM: tags, valid bits, LRU ranks ---------------------------------------------------------
  (* mem2reg *) logic [TAG_W-1:0] tags[0:LINES-1];  // registers (every line is compared at once)
  logic [LINES-1:0] valid;
  logic [LINES*SW-1:0] rank;  // among the valid lines: 0 = least recently used .. used-1 = most
  logic [VW-1:0] used;  // valid lines

  logic [TAG_W-1:0] cell_tag;
  assign cell_tag = req_cell[63-:TAG_W];

  logic [LINES-1:0] match;
  always_comb for (int i = 0; i < LINES; i++) match[i] = valid[i] && tags[i] == cell_tag;

  // Line selection in one-hot form, with reductions written as reduction operators (|v), which
  // synthesis builds as balanced trees, and a log-depth prefix OR: no priority chain grows with LINES.
  // The matching line (at most one per tag: an invariant), the lowest free line, the least recently
  // used line.
  logic hit;
  logic [LINES-1:0] free_1h, lru_1h;
  always_comb begin
    logic [LINES-1:0] p;  // p[i]: a free line at or below i (Kogge-Stone prefix OR, log2(LINES) rounds)
    hit = |match;
    p = ~valid;
    for (int d = 1; d < LINES; d = d * 2) p = p | (p << d);
    free_1h = ~valid & ~(p << 1);
    for (int i = 0; i < LINES; i++) lru_1h[i] = valid[i] && rank[(i)*SW+:SW] == '0;
  end

  // The index of a one-hot vector's set bit: bit b is the OR over the lines whose index has bit b set.
  function automatic logic [SW-1:0] encode(input logic [LINES-1:0] onehot);
    logic [SW-1:0] e;
    logic [LINES-1:0] m;
    for (int b = 0; b < SW; b++) begin
      for (int i = 0; i < LINES; i++) m[i] = onehot[i] && ((i >> b) & 1) != 0;
      e[b] = |m;
    end
    encode = e;
  endfunction

  // ---- pipeline control ----------------------------------------------------------------------------
  logic stall, accept;
  logic s2_valid;
  logic [2:0] s2_op;
  logic s2_hit, s2_fresh;
  logic [SW-1:0] s2_slot;
  logic [63:0] s2_word;
  logic out_valid[0:LATENCY-1-1];  // delay stages 2 .. LATENCY (index 0 = the register after stage 2)
  assign stall = out_valid[LATENCY-2] && !resp_ready;
  assign req_ready = !stall && rst_n;
  assign accept = req_valid && req_ready;

  // Stage 1's action on the replacement state, and the line it concerns (sel_1h, s1_slot).
  logic do_ref, do_alloc_free, do_evict, do_inval;
  logic [LINES-1:0] sel_1h;
  always_comb begin
    do_ref = 1'b0;
    do_alloc_free = 1'b0;
    do_evict = 1'b0;
    do_inval = 1'b0;
    if (accept) begin
      unique case (req_op)
        OP_UPDATE:
        if (hit) do_ref = 1'b1;
        else if (used != VW'(LINES)) do_alloc_free = 1'b1;
        else do_evict = 1'b1;
        OP_COL, OP_NN, OP_LINE: do_ref = hit;
        OP_INVAL: do_inval = hit;
        default: ;
      endcase
    end
    sel_1h = do_alloc_free ? free_1h : (do_evict ? lru_1h : match);
  end

  logic [SW-1:0] s1_slot, slot_rank;
  always_comb begin
    logic [LINES-1:0] m;
    s1_slot = encode(sel_1h);
    for (int b = 0; b < SW; b++) begin  // the selected line's rank: an AND-OR tree per bit
      for (int i = 0; i < LINES; i++) m[i] = sel_1h[i] && rank[i*SW+b];
      slot_rank[b] = |m;
    end
  end

  // LRU: a reference, an eviction (the victim is rank 0) and an invalidation all close the gap above
  // the line's rank; the referenced and the newly filled lines become the most recent. Ranks of
  // invalid lines are don't-care.
  logic [LINES*SW-1:0] rank_d;
  always_comb begin
    for (int i = 0; i < LINES; i++) begin
      if (sel_1h[i] && (do_ref || do_evict)) rank_d[(i)*SW+:SW] = SW'(used - VW'(1));
      else if (sel_1h[i] && do_alloc_free) rank_d[(i)*SW+:SW] = SW'(used);
      else if ((do_ref || do_evict || do_inval) && valid[i] && rank[(i)*SW+:SW] > slot_rank)
        rank_d[(i)*SW+:SW] = rank[(i)*SW+:SW] - SW'(1);
      else rank_d[(i)*SW+:SW] = rank[(i)*SW+:SW];
    end
  end

  always_ff @(posedge clk) begin
    rank <= rank_d;
    if (do_alloc_free || do_evict) tags[s1_slot] <= cell_tag;
    if (!rst_n) begin
      valid <= '0;
      used <= '0;
    end else begin
      if (do_alloc_free) begin
        valid[s1_slot] <= 1'b1;
        used <= used + VW'(1);
      end
      if (do_inval) begin
        valid[s1_slot] <= 1'b0;
        used <= used - VW'(1);
      end
    end
  end

  always_ff @(posedge clk) begin
    if (!rst_n) begin
      s2_valid <= 1'b0;
    end else if (!stall) begin
      s2_valid <= accept;
      s2_op <= req_op;
      s2_hit <= hit;
      s2_fresh <= do_alloc_free || do_evict;
      s2_slot <= s1_slot;
      s2_word <= word_canon;
    end
  end

  // ---- stage 2: the line -----------------------------------------------------------------------------
  logic [LW-1:0] data[0:LINES-1];  // the data array (memory)
  logic [CW-1:0] count[0:LINES-1];  // entries in use
  logic [EW-1:0] start[0:LINES-1];  // ring index of the oldest entry

  logic [LW-1:0] line_rd, line_wr;
  logic [CW-1:0] cnt, cnt_wr;
  logic [EW-1:0] st, st_wr;
  assign line_rd = data[s2_slot];
  assign cnt = s2_fresh ? '0 : count[s2_slot];
  assign st = s2_fresh ? '0 : start[s2_slot];

  // (base + k) mod ENTRIES for 0 <= k < ENTRIES, in EW + 1 bits (a narrow adder, not a 32-bit one).
  /* verilator lint_off UNUSEDSIGNAL */  // k < ENTRIES: its high bits are zero
  function automatic logic [EW-1:0] ring(input logic [EW-1:0] base, input integer k);
    /* verilator lint_on UNUSEDSIGNAL */
    logic [EW:0] i;
    i = {1'b0, base} + (EW + 1)'(k);
    if (i >= (EW + 1)'(ENTRIES)) i = i - (EW + 1)'(ENTRIES);
    ring = i[EW-1:0];
  endfunction

  // The line in age order (k = 0 the oldest entry): ENTRIES rotations of the ring by its start, each
  // word selected by a mux of depth log2(ENTRIES).
  logic [63:0] aged[0:ENTRIES-1];
  logic [ENTRIES-1:0] present, is_node, is_col, is_free;
  always_comb begin
    for (int k = 0; k < ENTRIES; k++) begin
      aged[k] = '0;  // an ENTRIES-way AND-OR select, not a shifter over the whole line
      for (int j = 0; j < ENTRIES; j++) if (ring(st, k) == EW'(j)) aged[k] = aged[k] | line_rd[64*j+:64];
      present[k] = s2_hit && 32'(cnt) > k;
      is_node[k] = present[k] && aged[k][55:0] != NO_ADDRESS;
      is_col[k] = present[k] && aged[k][63:56] == 8'd1;
      is_free[k] = !present[k] || aged[k][63:56] == 8'd0;
    end
  end

  // Node entries from the newest end: newer[k] = node entries newer than k (a prefix count), so
  // entry k goes to output position newer[k]; the newest node entry is the one with newer[k] == 0.
  logic [7:0] newer[0:ENTRIES-1];
  always_comb begin
    logic [7:0] n;
    n = '0;
    for (int k = ENTRIES - 1; k >= 0; k--) begin
      newer[k] = n;
      n = n + {7'd0, is_node[k]};
    end
  end

  logic [63:0] ans_value;
  logic [7:0] ans_count;
  logic [ENTRIES*56-1:0] ans_line;
  logic [55:0] newest;
  logic write_line;
  logic [EW-1:0] wpos;
  always_comb begin
    newest = NO_ADDRESS;
    ans_line = '0;
    ans_count = '0;
    for (int k = 0; k < ENTRIES; k++) begin
      if (is_node[k] && newer[k] == 8'd0) newest = aged[k][55:0];
      for (int j = 0; j < ENTRIES; j++)
        if (is_node[k] && newer[k] == 8'(j)) ans_line[56*j+:56] = aged[k][55:0];
      ans_count = ans_count + {7'd0, is_node[k]};
    end
    ans_value = '0;
    if (s2_op == OP_NN) ans_value = {8'd0, newest};
    // COLLISION if any entry says so; NO_COLLISION if every entry does; MISS otherwise or on a miss.
    if (s2_op == OP_COL) ans_value = !s2_hit ? 64'd2 : (|is_col ? 64'd1 : (&is_free ? 64'd0 : 64'd2));
    if (s2_op != OP_LINE) begin
      ans_line = '0;
      ans_count = '0;
    end
    // An update appends at the ring position after the newest entry, or overwrites the oldest of a
    // full line; the line is written back whole. OP_INVAL leaves the data alone (a later allocation
    // starts the line afresh).
    write_line = s2_op == OP_UPDATE;
    wpos = (32'(cnt) < ENTRIES) ? ring(st, 32'(cnt)) : st;
    line_wr = line_rd;
    for (int k = 0; k < ENTRIES; k++) if (wpos == EW'(k)) line_wr[64*k+:64] = s2_word;
    cnt_wr = (32'(cnt) < ENTRIES) ? cnt + CW'(1) : cnt;
    st_wr = (32'(cnt) < ENTRIES) ? st : ring(st, 1);
  end

  always_ff @(posedge clk) begin
    if (s2_valid && !stall && write_line) begin
      data[s2_slot] <= line_wr;
      count[s2_slot] <= cnt_wr;
      start[s2_slot] <= st_wr;
    end
  end

  // ---- response delay stages ------------------------------------------------------------------------
  logic [2:0] d_op[0:LATENCY-1-1];
  logic [63:0] d_value[0:LATENCY-1-1];
  logic [7:0] d_count[0:LATENCY-1-1];
  logic [ENTRIES*56-1:0] d_line[0:LATENCY-1-1];
  always_ff @(posedge clk) begin
    if (!rst_n) begin
      for (int i = 0; i < LATENCY - 1; i++) out_valid[i] <= 1'b0;
    end else if (!stall) begin
      out_valid[0] <= s2_valid;
      d_op[0] <= s2_op;
      d_value[0] <= ans_value;
      d_count[0] <= ans_count;
      d_line[0] <= ans_line;
      for (int i = 1; i < LATENCY - 1; i++) begin
        out_valid[i] <= out_valid[i-1];
        d_op[i] <= d_op[i-1];
        d_value[i] <= d_value[i-1];
        d_count[i] <= d_count[i-1];
        d_line[i] <= d_line[i-1];
      end
    end
  end
  assign resp_valid = out_valid[LATENCY-2];
  assign resp_op = d_op[LATENCY-2];
  assign resp_value = d_value[LATENCY-2];
  assign resp_count = d_count[LATENCY-2];
  assign resp_line = d_line[LATENCY-2];

  // ---- invariants (simulation; Verilator --assert) --------------------------------------------------
`ifndef SYNTHESIS
  // One line per tag; the valid lines' LRU ranks are a permutation of 0 .. used-1; used counts them.
  always_ff @(posedge clk) begin
    if (rst_n) begin
      automatic int n = 0;
      automatic logic [LINES-1:0] seen = '0;
      for (int i = 0; i < LINES; i++) begin
        if (valid[i]) begin
          n++;
          assert (32'(rank[(i)*SW+:SW]) < 32'(used))
          else $error("morton_store: line %0d has rank %0d >= %0d valid lines", i, rank[(i)*SW+:SW], used);
          assert (!seen[rank[(i)*SW+:SW]])
          else $error("morton_store: LRU rank %0d held twice", rank[(i)*SW+:SW]);
          seen[rank[(i)*SW+:SW]] = 1'b1;
          if (LINES <= 64)  // O(LINES^2) per cycle: small configurations only; match is one-hot always
            for (int j = i + 1; j < LINES; j++)
              assert (!(valid[j] && tags[j] == tags[i]))
            else $error("morton_store: lines %0d and %0d hold the same tag", i, j);
        end
      end
      assert (n == 32'(used))
      else $error("morton_store: %0d valid lines, the count says %0d", n, used);
      assert ($onehot0(match))
      else $error("morton_store: the tag matches more than one line");
    end
  end
  // A response is held while it is not taken.
  logic was_stalled;
  logic [63:0] held_value;
  always_ff @(posedge clk) begin
    was_stalled <= rst_n && stall;
    held_value <= resp_value;
    if (rst_n && was_stalled) assert (resp_valid && resp_value == held_value)
      else $error("morton_store: a stalled response changed");
  end
`endif
endmodule
