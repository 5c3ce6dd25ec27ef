#include "chip_model/cycle_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

#include "core/check.h"

namespace vpsim {
namespace {

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

constexpr int kBus = int(Stage::kBus);
constexpr int kCommand = int(Stage::kCommand);
constexpr int kFetch = int(Stage::kFetch);
constexpr int kTransform = int(Stage::kTransform);
constexpr int kLighting = int(Stage::kLighting);
constexpr int kDivide = int(Stage::kDivide);
constexpr int kOutput = int(Stage::kOutput);

constexpr uint64_t kHeaderBytes = 8;  // stream_format.h's packet header
constexpr uint64_t kCountBits = 32;   // a vertex block's vertex count

enum class Activity { kIdle, kBusy, kStalled };

// A stage held up by a full output FIFO is stalled for the cycle even if it
// did part of its work first (a partly filled SIMD issue under back-pressure
// is the stall's cost, not throughput); else busy if it worked, else idle.
Activity Classify(bool worked, Activity blocked) {
  if (blocked == Activity::kStalled) return Activity::kStalled;
  return worked ? Activity::kBusy : Activity::kIdle;
}

// What the stages need of one work item, computed once.
struct Item {
  uint64_t bytes = 0;       // on the bus, header included
  uint64_t header_bytes = 0;
  uint64_t bursts = 0;
  uint64_t vertices = 0;
  uint64_t divided = 0;
  uint64_t first_vertex = 0;
  uint64_t packets = 0;
  // An indexed batch's data is in vertex memory, not on the bus; its
  // divided vertices are its first `divided` (FrameWorkItem).
  bool local = false;
  bool to_fetch = false;    // has stream bits or vertices for the unpacker
  uint64_t stream_bits = 0;
  uint64_t head_bits = 0;   // read before the first vertex
  uint64_t vertex_bits = 0; // per vertex
  uint64_t transform_slots = 0;  // MAC lanes per cycle at this width
  uint64_t transform_macs =
      0;  // per vertex (BatchWork::transform_macs_per_vertex)
  // Lighting, in units of 1 / lit_vertices issues: a lit vertex costs
  // lighting_issues units, the unit takes lit_vertices * rate per cycle, so
  // a batch takes ceil(lighting_issues / rate) cycles, as in TimeBatch.
  bool lit = false;
  uint64_t lit_vertices = 0;
  uint64_t lighting_cost = 0;
  uint64_t lighting_capacity = 0;
};

// A stage's position in the item list, and its vertex in progress.
struct Cursor {
  size_t item = 0;
  uint64_t vertex = 0;
  bool reserved = false;    // output slot held for `vertex`
  uint64_t remaining = 0;   // cost units left on `vertex`
};

struct Arrival {
  uint64_t cycle;
  size_t item;
  uint64_t bytes;
};

struct FetchTicket {
  size_t item;
  uint64_t ready;
};

class Simulator {
 public:
  Simulator(const ChipConfig& config, std::span<const FrameWorkItem> work,
            std::span<const uint8_t> clipped, bool baseline);
  CycleTiming Run();

 private:
  Activity StepBus();
  Activity StepCommand();
  Activity StepFetch();
  Activity StepTransform();
  Activity StepLighting();
  bool LightingDrained() const {
    return to_light_.size() == 0 && to_light_.reserved() == 0;
  }
  Activity StepDivide();
  Activity StepOutput();
  void StartBusPacket(size_t item);
  void Release(size_t item, uint64_t upto);
  void SkipEmpty(Cursor& c) const;
  bool Divided(const Cursor& c) const;
  bool Done() const;

  const ChipConfig& config_;
  std::span<const uint8_t> clipped_;
  std::vector<Item> items_;
  uint64_t total_vertices_ = 0;
  uint64_t now_ = 0;

  // Bus.
  size_t bus_item_ = 0;
  uint64_t bus_overhead_left_ = 0;
  uint64_t bus_transfer_cycle_ = 0;
  uint64_t bus_burst_ = 0;
  bool bus_reserved_ = false;
  double bus_bytes_per_cycle_ = 0;
  std::deque<Arrival> arrivals_;
  uint64_t buffer_capacity_ = 0;
  uint64_t buffer_used_ = 0;  // reserved by the bus, not yet released
  std::vector<uint64_t> arrived_, released_;
  uint64_t bursts_ = 0;

  // Command processor.
  size_t cp_item_ = 0;
  bool cp_started_ = false;
  uint64_t cp_left_ = 0;
  std::deque<FetchTicket> fetch_queue_;
  size_t fetch_queue_capacity_ = 0;

  // Fetch.
  bool fetch_active_ = false;
  size_t fetch_item_ = 0;
  uint64_t fetch_consumed_ = 0;
  uint64_t fetch_vertex_ = 0;
  bool fetch_reserved_ = false;
  size_t fetch_packets_left_ = 0;

  VertexFifo to_transform_, to_light_, to_divide_, to_output_;
  Cursor transform_, divide_, output_;
  bool transform_to_light_ = false;  // where the transform's slot is held
  // Per entry of to_light_, in the same order: its batch and lighting cost
  // (0 for an unlit vertex passing through).
  struct LightTicket {
    size_t item;
    uint64_t cost;
  };
  std::deque<LightTicket> light_tickets_;
  bool light_reserved_ = false;
  uint64_t light_remaining_ = 0;
  uint64_t transform_latency_ = 0, divide_latency_ = 0, lighting_latency_ = 0;
  uint64_t divide_cost_ = 0, divide_capacity_ = 0;
  uint64_t vertices_out_ = 0;
  uint64_t first_output_cycle_ = 0;

  // The item each stage last worked on, and per item the busy cycles each
  // stage spent on it.
  size_t work_item_[kStageCount] = {};
  std::vector<std::array<uint64_t, kStageCount>> item_busy_;
};

Simulator::Simulator(const ChipConfig& config, std::span<const FrameWorkItem> work,
                     std::span<const uint8_t> clipped, bool baseline)
    : config_(config),
      clipped_(clipped),
      to_transform_(config.fifo_depth_vertices),
      to_light_(config.fifo_depth_vertices),
      to_divide_(config.fifo_depth_vertices),
      to_output_(config.fifo_depth_vertices) {
  const uint64_t burst = uint64_t(config.bus_burst_bytes);
  bus_bytes_per_cycle_ = config.bus_bytes_per_cycle();
  buffer_capacity_ = InputBufferBytes(config);
  fetch_queue_capacity_ = size_t(config.fifo_depth_vertices);
  transform_latency_ = TransformLatencyCycles(config);
  divide_latency_ = DivideLatencyCycles(config);
  lighting_latency_ = uint64_t(config.lighting_latency_cycles);
  // The divide unit's shared issue port in units of 1 / (lanes * rr * mr)
  // cycles: a reciprocal costs mr units, a MAC rr units.
  const uint64_t rr = uint64_t(config.reciprocal_issues_per_cycle);
  const uint64_t mr = uint64_t(config.simd_mac_issues_per_cycle);
  const uint64_t lanes32 =
      uint64_t(config.simd_width_bits / config.LaneWidthFor(kDivideOperandBits));
  divide_cost_ = mr + uint64_t(kDivideMacsPerVertex) * rr;
  divide_capacity_ = lanes32 * rr * mr;

  items_.reserve(work.size());
  for (const FrameWorkItem& w : work) {
    const BatchWork& b = baseline ? w.baseline : w.work;
    Item it;
    it.bytes = b.bus_bytes;
    it.header_bytes = std::min(kHeaderBytes, b.bus_bytes);
    it.bursts = CeilDiv(b.bus_bytes, burst);
    it.vertices = b.vertices;
    it.divided = b.divided;
    it.first_vertex = w.first_vertex;
    it.packets = b.packets;
    it.local = w.kind == FrameWorkItem::Kind::kIndexedBatch;
    it.stream_bits = b.stream_bits;
    it.to_fetch = b.stream_bits > 0 || b.vertices > 0;
    if (b.vertices > 0) {
      const uint64_t per_vertex = b.bits == 0 ? 96 : 3 * uint64_t(b.bits);
      if (b.stream_bits >= per_vertex * b.vertices) {
        it.vertex_bits = per_vertex;
        it.head_bits = std::min(kCountBits, b.stream_bits - per_vertex * b.vertices);
      } else {
        // A hand-made item with fewer stream bits than its vertices need:
        // spread the bits it has.
        it.vertex_bits = b.stream_bits / b.vertices;
        it.head_bits = 0;
      }
      const int operand_bits = b.transform_bits != 0 ? b.transform_bits
                               : b.bits == 0         ? 32
                                                     : b.bits;
      it.transform_macs = b.transform_macs_per_vertex;
      it.transform_slots = uint64_t(config.simd_width_bits / config.LaneWidthFor(operand_bits)) *
                           uint64_t(config.simd_mac_issues_per_cycle);
    } else {
      it.head_bits = b.stream_bits;
    }
    if (b.lit() && b.vertices > 0) {
      VPSIM_CHECK_MSG(b.lit_vertices <= b.vertices, "cycle model: more lit vertices than vertices");
      it.lit = true;
      it.lit_vertices = b.lit_vertices;
      it.lighting_cost = b.lighting_issues;
      it.lighting_capacity = b.lit_vertices * uint64_t(config.lighting_issues_per_cycle);
    }
    total_vertices_ += it.vertices;
    if (it.to_fetch) ++fetch_packets_left_;
    items_.push_back(it);
  }
  arrived_.assign(items_.size(), 0);
  released_.assign(items_.size(), 0);
  item_busy_.assign(items_.size(), {});
  StartBusPacket(0);
  SkipEmpty(transform_);
  SkipEmpty(divide_);
  SkipEmpty(output_);
}

void Simulator::StartBusPacket(size_t item) {
  bus_item_ = item;
  // An item that is not a packet (an indexed batch) costs the bus nothing.
  const bool packet = item < items_.size() && items_[item].packets > 0;
  // One transaction per packet of the item (a vertex block carries the
  // attribute blocks before it, Chip::FoldAttributeTiming).
  bus_overhead_left_ =
      packet ? items_[item].packets * uint64_t(config_.bus_transaction_overhead_cycles) : 0;
  bus_transfer_cycle_ = 0;
  bus_burst_ = 0;
  bus_reserved_ = false;
}

void Simulator::Release(size_t item, uint64_t upto) {
  upto = std::min(upto, arrived_[item]);
  if (upto > released_[item]) {
    buffer_used_ -= upto - released_[item];
    released_[item] = upto;
  }
}

void Simulator::SkipEmpty(Cursor& c) const {
  while (c.item < items_.size() && c.vertex == items_[c.item].vertices) {
    ++c.item;
    c.vertex = 0;
  }
}

bool Simulator::Divided(const Cursor& c) const {
  const Item& it = items_[c.item];
  if (clipped_.empty() || it.local) return c.vertex < it.divided;
  const uint64_t v = it.first_vertex + c.vertex;
  VPSIM_CHECK_MSG(v < clipped_.size(), "cycle model: clip flags shorter than the frame");
  return clipped_[v] == 0;
}

// The bus streams packets in order: per packet its overhead, then bursts.
// Zero-length steps (no overhead, no bursts) fall through to the next packet
// in the same cycle.
Activity Simulator::StepBus() {
  bool moved = false;
  while (bus_item_ < items_.size()) {
    const Item& it = items_[bus_item_];
    if (bus_overhead_left_ > 0) {
      if (moved) return Activity::kBusy;  // one packet per cycle
      --bus_overhead_left_;
      work_item_[kBus] = bus_item_;
      moved = true;
      if (bus_overhead_left_ > 0 || it.bursts > 0) return Activity::kBusy;
      StartBusPacket(bus_item_ + 1);
      return Activity::kBusy;
    }
    bool transferred = false;
    while (bus_burst_ < it.bursts) {
      const uint64_t burst = uint64_t(config_.bus_burst_bytes);
      const uint64_t bytes = std::min(burst, it.bytes - bus_burst_ * burst);
      if (!bus_reserved_) {
        if (buffer_used_ + bytes > buffer_capacity_) {
          return moved ? Activity::kBusy : Activity::kStalled;
        }
        buffer_used_ += bytes;
        bus_reserved_ = true;
      }
      if (!transferred) {
        if (moved) return Activity::kBusy;
        ++bus_transfer_cycle_;
        work_item_[kBus] = bus_item_;
        transferred = moved = true;
      }
      // The same expression as TimeBatch's bus stage, so that a packet's
      // last burst lands on the cycle the approximate model charges.
      const uint64_t done_at = uint64_t(
          std::ceil(double((bus_burst_ + 1) * burst) / bus_bytes_per_cycle_));
      if (bus_transfer_cycle_ < done_at) return Activity::kBusy;
      arrivals_.push_back(
          {now_ + uint64_t(config_.bus_latency_cycles), bus_item_, bytes});
      ++bus_burst_;
      ++bursts_;
      bus_reserved_ = false;
    }
    StartBusPacket(bus_item_ + 1);
    if (moved) return Activity::kBusy;
  }
  return moved ? Activity::kBusy : Activity::kIdle;
}

Activity Simulator::StepCommand() {
  bool acted = false;
  while (cp_item_ < items_.size()) {
    const Item& it = items_[cp_item_];
    if (!it.to_fetch) Release(cp_item_, arrived_[cp_item_]);
    if (!cp_started_) {
      if (arrived_[cp_item_] < it.header_bytes) {
        return acted ? Activity::kBusy : Activity::kIdle;
      }
      cp_started_ = true;
      cp_left_ = it.packets * uint64_t(config_.command_cycles_per_packet);
      if (it.to_fetch) Release(cp_item_, it.header_bytes);
    }
    if (cp_left_ > 0) {
      if (acted) return Activity::kBusy;
      --cp_left_;
      work_item_[kCommand] = cp_item_;
      acted = true;
      if (cp_left_ > 0) return Activity::kBusy;
    }
    if (it.to_fetch) {
      if (fetch_queue_.size() >= fetch_queue_capacity_) {
        return acted ? Activity::kBusy : Activity::kStalled;
      }
      fetch_queue_.push_back({cp_item_, now_ + 1});
    } else if (arrived_[cp_item_] < it.bytes) {
      // A state packet is applied once all of it has arrived.
      return acted ? Activity::kBusy : Activity::kIdle;
    }
    ++cp_item_;
    cp_started_ = false;
    if (acted) return Activity::kBusy;
  }
  return acted ? Activity::kBusy : Activity::kIdle;
}

Activity Simulator::StepFetch() {
  uint64_t capacity = uint64_t(config_.unpack_bits_per_cycle);
  bool worked = false;
  Activity blocked = Activity::kIdle;
  while (capacity > 0) {
    if (!fetch_active_) {
      if (worked || fetch_queue_.empty() || fetch_queue_.front().ready > now_) break;
      fetch_item_ = fetch_queue_.front().item;
      fetch_queue_.pop_front();
      fetch_active_ = true;
      fetch_consumed_ = 0;
      fetch_vertex_ = 0;
      fetch_reserved_ = false;
    }
    const Item& it = items_[fetch_item_];
    uint64_t segment_end = it.stream_bits;
    bool vertex_segment = false;
    if (fetch_consumed_ < it.head_bits) {
      segment_end = it.head_bits;
    } else if (fetch_vertex_ < it.vertices) {
      segment_end = it.head_bits + (fetch_vertex_ + 1) * it.vertex_bits;
      vertex_segment = true;
    }
    if (vertex_segment && !fetch_reserved_) {
      if (!to_transform_.CanReserve()) {
        blocked = Activity::kStalled;
        break;
      }
      to_transform_.Reserve();
      fetch_reserved_ = true;
    }
    const uint64_t arrived_bits =
        it.local ? it.stream_bits
                 : (arrived_[fetch_item_] > it.header_bytes ? arrived_[fetch_item_] - it.header_bytes
                                                            : 0) *
                       8;
    const uint64_t available = arrived_bits > fetch_consumed_ ? arrived_bits - fetch_consumed_ : 0;
    const uint64_t take = std::min({capacity, segment_end - fetch_consumed_, available});
    if (take > 0) {
      fetch_consumed_ += take;
      capacity -= take;
      worked = true;
    } else if (segment_end > fetch_consumed_) {
      break;  // waiting for the bus
    }
    if (vertex_segment && fetch_consumed_ == segment_end) {
      to_transform_.Push(now_ + 1);
      ++fetch_vertex_;
      fetch_reserved_ = false;
    }
    Release(fetch_item_, it.header_bytes + fetch_consumed_ / 8);
    if (fetch_consumed_ == it.stream_bits && fetch_vertex_ == it.vertices) {
      if (arrived_[fetch_item_] < it.bytes) break;  // the packet's padding
      Release(fetch_item_, it.bytes);
      fetch_active_ = false;
      --fetch_packets_left_;
      break;  // the packet's last unpack cycle is not shared with the next
    }
  }
  if (worked) work_item_[kFetch] = fetch_item_;
  return Classify(worked, blocked);
}

Activity Simulator::StepTransform() {
  Cursor& c = transform_;
  if (c.item >= items_.size()) return Activity::kIdle;
  const size_t item = c.item;
  uint64_t capacity = items_[item].transform_slots;
  bool worked = false;
  Activity blocked = Activity::kIdle;
  while (capacity > 0) {
    if (!to_transform_.FrontReady(now_)) break;
    if (!c.reserved) {
      // A lit batch's vertices go to the lighting unit. An unlit batch's
      // bypass it when it is empty, else pass through it behind the lit
      // ones (the order of vertices never changes).
      const bool to_light = items_[c.item].lit || !LightingDrained();
      VertexFifo& next = to_light ? to_light_ : to_divide_;
      if (!next.CanReserve() || (!to_light && !LightingDrained())) {
        blocked = Activity::kStalled;
        break;
      }
      next.Reserve();
      transform_to_light_ = to_light;
      c.reserved = true;
      c.remaining = items_[c.item].transform_macs;
    }
    const uint64_t pay = std::min(capacity, c.remaining);
    c.remaining -= pay;
    capacity -= pay;
    worked = true;
    if (c.remaining > 0) break;
    to_transform_.Pop();
    if (transform_to_light_) {
      const Item& it = items_[c.item];
      to_light_.Push(now_ + transform_latency_);
      light_tickets_.push_back(
          {c.item, it.lit && c.vertex < it.lit_vertices ? it.lighting_cost : 0});
    } else {
      to_divide_.Push(now_ + transform_latency_);
    }
    c.reserved = false;
    ++c.vertex;
    if (c.vertex == items_[c.item].vertices) {
      SkipEmpty(c);
      break;  // the batch's last issue may be partly idle
    }
  }
  if (worked) work_item_[kTransform] = item;
  return Classify(worked, blocked);
}

// Lighting takes its work from the tickets: a batch's lit vertices cost
// lighting_cost units of its lighting_capacity per cycle; a vertex of cost 0
// passes in a cycle. As elsewhere, a cycle's work never spans two batches.
Activity Simulator::StepLighting() {
  size_t item = items_.size();
  uint64_t capacity = 0;
  bool worked = false;
  Activity blocked = Activity::kIdle;
  while (to_light_.FrontReady(now_)) {
    const LightTicket ticket = light_tickets_.front();
    if (item == items_.size()) {
      item = ticket.item;
      capacity = items_[item].lighting_capacity;
    } else if (ticket.item != item) {
      break;
    }
    if (!light_reserved_) {
      if (ticket.cost > 0 && capacity == 0) break;
      if (!to_divide_.CanReserve()) {
        blocked = Activity::kStalled;
        break;
      }
      to_divide_.Reserve();
      light_reserved_ = true;
      light_remaining_ = ticket.cost;
    }
    const bool lit = light_remaining_ > 0;
    const uint64_t pay = std::min(capacity, light_remaining_);
    light_remaining_ -= pay;
    capacity -= pay;
    worked |= pay > 0;
    if (light_remaining_ > 0) break;
    to_light_.Pop();
    light_tickets_.pop_front();
    to_divide_.Push(now_ + (lit ? lighting_latency_ : 1));
    light_reserved_ = false;
  }
  if (worked) work_item_[kLighting] = item;
  return Classify(worked, blocked);
}

Activity Simulator::StepDivide() {
  Cursor& c = divide_;
  if (c.item >= items_.size()) return Activity::kIdle;
  const size_t item = c.item;
  uint64_t capacity = divide_capacity_;
  bool worked = false;
  Activity blocked = Activity::kIdle;
  while (capacity > 0) {
    if (!to_divide_.FrontReady(now_)) break;
    if (!c.reserved) {
      if (!to_output_.CanReserve()) {
        blocked = Activity::kStalled;
        break;
      }
      to_output_.Reserve();
      c.reserved = true;
      c.remaining = Divided(c) ? divide_cost_ : 0;
    }
    const bool divided = c.remaining > 0;
    const uint64_t pay = std::min(capacity, c.remaining);
    c.remaining -= pay;
    capacity -= pay;
    worked |= pay > 0;
    if (c.remaining > 0) break;
    to_divide_.Pop();
    // A clipped vertex is only flagged: it bypasses the divider.
    to_output_.Push(now_ + (divided ? divide_latency_ : 1));
    c.reserved = false;
    ++c.vertex;
    if (c.vertex == items_[c.item].vertices) {
      SkipEmpty(c);
      break;
    }
  }
  if (worked) work_item_[kDivide] = item;
  return Classify(worked, blocked);
}

Activity Simulator::StepOutput() {
  Cursor& c = output_;
  if (c.item >= items_.size()) return Activity::kIdle;
  const size_t item = c.item;
  uint64_t capacity = uint64_t(config_.output_vertices_per_cycle);
  bool worked = false;
  while (capacity > 0 && to_output_.FrontReady(now_)) {
    to_output_.Pop();
    --capacity;
    worked = true;
    if (vertices_out_++ == 0) first_output_cycle_ = now_ + 1;
    ++c.vertex;
    if (c.vertex == items_[c.item].vertices) {
      SkipEmpty(c);
      break;
    }
  }
  if (worked) {
    work_item_[kOutput] = item;
    return Activity::kBusy;
  }
  return Activity::kIdle;
}

bool Simulator::Done() const {
  return bus_item_ == items_.size() && arrivals_.empty() && cp_item_ == items_.size() &&
         fetch_packets_left_ == 0 && vertices_out_ == total_vertices_;
}

CycleTiming Simulator::Run() {
  CycleTiming result;
  if (items_.empty()) return result;
  // A frame that makes no progress for this long is a bug in the model
  // (a reservation that is never released), not a slow chip.
  const uint64_t patience = 1000000 + uint64_t(config_.bus_latency_cycles) +
                            transform_latency_ + lighting_latency_ + divide_latency_;
  uint64_t last_progress = 0;
  for (now_ = 0;; ++now_) {
    bool progress = false;
    while (!arrivals_.empty() && arrivals_.front().cycle <= now_) {
      arrived_[arrivals_.front().item] += arrivals_.front().bytes;
      arrivals_.pop_front();
      progress = true;
    }
    // Downstream first: a slot freed this cycle can be refilled this cycle.
    Activity a[kStageCount];
    a[kOutput] = StepOutput();
    a[kDivide] = StepDivide();
    a[kLighting] = StepLighting();
    a[kTransform] = StepTransform();
    a[kFetch] = StepFetch();
    a[kCommand] = StepCommand();
    a[kBus] = StepBus();
    for (int s = 0; s < kStageCount; ++s) {
      switch (a[s]) {
        case Activity::kBusy:
          ++result.timing.stage_busy_cycles[s];
          ++item_busy_[work_item_[s]][s];
          progress = true;
          break;
        case Activity::kStalled: ++result.stalled_cycles[s]; break;
        case Activity::kIdle: ++result.idle_cycles[s]; break;
      }
    }
    if (progress) last_progress = now_;
    if (Done()) break;
    VPSIM_CHECK_MSG(now_ - last_progress < patience, "cycle model made no progress");
  }
  result.timing.frame_cycles = now_ + 1;
  result.timing.fill_cycles = first_output_cycle_;
  result.vertices_out = vertices_out_;
  result.bus_bursts = bursts_;
  for (size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].vertices == 0) continue;
    int best = 0;
    for (int s = 1; s < kStageCount; ++s) {
      if (item_busy_[i][s] > item_busy_[i][best]) best = s;
    }
    ++result.timing.bottleneck_batches[best];
  }
  return result;
}

}  // namespace

VertexFifo::VertexFifo(int capacity) : slots_(size_t(std::max(capacity, 1))) {
  VPSIM_CHECK(capacity >= 1);
}

void VertexFifo::Reserve() {
  VPSIM_CHECK(CanReserve());
  ++reserved_;
}

void VertexFifo::Push(uint64_t ready_cycle) {
  VPSIM_CHECK(reserved_ > 0);
  --reserved_;
  slots_[(head_ + count_) % slots_.size()] = ready_cycle;
  ++count_;
}

void VertexFifo::Pop() {
  VPSIM_CHECK(count_ > 0);
  head_ = (head_ + 1) % slots_.size();
  --count_;
}

uint64_t TransformLatencyCycles(const ChipConfig& config) {
  // Three dependent multiply-accumulates and the final add (as
  // DrawFillLatency's transform term).
  return uint64_t(3 * config.multiply_latency_cycles + config.add_latency_cycles);
}

uint64_t DivideLatencyCycles(const ChipConfig& config) {
  return uint64_t(config.reciprocal_latency_cycles + config.multiply_latency_cycles);
}

uint64_t InputBufferBytes(const ChipConfig& config) {
  return std::max(uint64_t(config.fifo_depth_vertices) * 12,
                  uint64_t(config.bus_burst_bytes));
}

CycleTiming RunCycleModel(const ChipConfig& config, std::span<const FrameWorkItem> items,
                          std::span<const uint8_t> clipped, bool baseline) {
  Simulator simulator(config, items, clipped, baseline);
  return simulator.Run();
}

}  // namespace vpsim
