#include "tools/trace_commands.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "api/trace_recorder.h"
#include "chip_model/chip_config.h"
#include "chip_model/fidelity.h"
#include "tools/fitted_context.h"
#include "tools/json_writer.h"
#include "workloads/trace_reader.h"

namespace vpsim {
namespace {

uint64_t FileBytes(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? uint64_t(st.st_size) : 0;
}

// The chip as `vpsim run` resolves it: a shipped name or a .cfg path.
Status ChipConfigPath(const std::string& chip, std::string* path,
                      std::string* name) {
  ChipConfig config;
  if (Status s = ResolveChipConfig(chip, ConfigsDir(), &config); !s.ok())
    return s;
  const bool is_path =
      chip.find('/') != std::string::npos || chip.ends_with(".cfg");
  *path = is_path ? chip : ConfigsDir() + "/" + chip + ".cfg";
  *name = config.name;
  return Status::Ok();
}

}  // namespace

std::string RecordUsage() {
  return R"(usage: vpsim record [SCENE] [vpsim run options] -o TRACE

Runs what `vpsim run` runs with the same scene file or options (see vpsim
run --help) and
records every call it makes to the driver API, with the data the calls read,
to the trace file TRACE, for `vpsim replay`.
)";
}

Status ParseRecordOptions(int argc, const char* const* argv,
                          RecordOptions* options, bool* help) {
  RecordOptions o;
  std::vector<const char*> run_args = {"run"};
  *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (flag == "-o" || flag == "--output") {
      if (i + 1 >= argc)
        return Status::Error("vpsim record: " + flag + " needs a value");
      o.trace_path = argv[++i];
      continue;
    }
    run_args.push_back(argv[i]);
  }
  if (o.trace_path.empty())
    return Status::Error("vpsim record: -o TRACE is required");
  bool run_help = false;
  if (Status s = ParseRunOptions(int(run_args.size()), run_args.data(), &o.run,
                                 &run_help);
      !s.ok()) {
    return s;
  }
  *options = o;
  return Status::Ok();
}

Status Record(const RecordOptions& options, RecordResult* result) {
  RecordNextContext(options.trace_path);
  const Status run = Run(options.run, &result->run);
  const Status trace = TakeRecordNextContextStatus();
  if (!run.ok()) return run;
  if (!trace.ok()) return Status::Error("vpsim record: " + trace.message());
  result->trace_bytes = FileBytes(options.trace_path);
  if (!options.run.quiet) {
    const size_t frames = result->run.frames.size();
    std::printf(
        "recorded %s: %llu bytes, %zu frames, %.0f bytes per frame\n",
        options.trace_path.c_str(), (unsigned long long)result->trace_bytes,
        frames,
        frames == 0 ? 0.0 : double(result->trace_bytes) / double(frames));
  }
  return Status::Ok();
}

std::string ReplayUsage() {
  return R"(usage: vpsim replay TRACE [options]

Issues the calls of a trace (vpsim record, or a program that called
vpStartTrace) to a fresh context and prints per frame: bus bytes (float32
baseline vs the chip), lane occupancy, bits per coordinate, frame cycles and
the speed-up. The same trace and options give the same statistics every time.

options:
  --chip NAME|FILE   chip configuration: a shipped name (geforce2,
                     pci-bus-starved, wide-simd, bit-sliced) or a .cfg file
                     (default geforce2), whatever the trace was recorded on
  --mode MODE        uniform or float32: override the precision mode the
                     trace sets (default: as recorded)
  --fidelity F       timing model: approximate or cycle, replacing the
                     trace's vpHint(VP_FIDELITY_HINT) calls (default: as
                     recorded; approximate until the trace hints), or fitted:
                     the throughput model of --model predicts each frame's
                     cycles and the chip is not simulated (no output
                     vertices: a trace that reads them back reads none)
  --model FILE       fit.json of vpsim fit, for --fidelity fitted
  --out DIR          output folder for frames.csv and frames.json
                     (default vpsim-out; "" writes nothing)
  --quiet            no per-frame lines
  --help             this text
)";
}

Status ParseReplayOptions(int argc, const char* const* argv,
                          ReplayCommandOptions* options, bool* help) {
  ReplayCommandOptions o;
  *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (flag == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (!flag.starts_with("-")) {
      if (!o.trace_path.empty()) {
        return Status::Error("vpsim replay: a second trace " + flag +
                             " (one at a time)");
      }
      o.trace_path = flag;
      continue;
    }
    if (i + 1 >= argc)
      return Status::Error("vpsim replay: " + flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--chip") {
      o.chip = value;
    } else if (flag == "--mode") {
      if (value != "uniform" && value != "float32") {
        return Status::Error("vpsim replay: --mode " + value +
                             ": expected uniform or float32");
      }
      o.mode = value;
    } else if (flag == "--out") {
      o.out_dir = value;
    } else if (flag == "--fidelity") {
      Fidelity fidelity;
      if (value != "fitted") {
        if (Status s = ParseFidelity(value, &fidelity); !s.ok()) {
          return Status::Error("vpsim replay: --fidelity: " + s.message());
        }
      }
      o.fidelity = value;
    } else if (flag == "--model") {
      o.model = value;
    } else {
      return Status::Error("vpsim replay: unknown option " + flag +
                           " (see vpsim replay --help)");
    }
  }
  if (o.trace_path.empty())
    return Status::Error("vpsim replay: no TRACE given");
  if ((o.fidelity == "fitted") != !o.model.empty()) {
    return Status::Error(o.model.empty()
                             ? "vpsim replay: --fidelity fitted needs --model FILE"
                             : "vpsim replay: --model needs --fidelity fitted");
  }
  *options = o;
  return Status::Ok();
}

Status ReplayCommand(const ReplayCommandOptions& options,
                     ReplayResult* result) {
  Trace trace;
  if (Status s = ReadTrace(options.trace_path, &trace); !s.ok()) return s;
  ReplayOptions replay;
  std::string chip_name;
  if (Status s =
          ChipConfigPath(options.chip, &replay.chip_config_path, &chip_name);
      !s.ok()) {
    return s;
  }
  replay.mode = options.mode;
  if (options.fidelity == "fitted") {
    const std::string model = options.model;
    replay.prepare_context = [model](VPcontext* context) {
      Status s = UseFittedLevel(context, model);
      return s.ok() ? s : Status::Error("vpsim replay: --model: " + s.message());
    };
  } else {
    replay.fidelity = options.fidelity;
  }
  const Status replayed = ReplayTrace(trace, replay, result);
  if (!replayed.ok()) return replayed;

  if (!options.quiet) {
    std::printf(
        "vpsim replay: %s, %zu calls, %llu frames, recorded on %s, replayed on "
        "%s, "
        "fidelity %s%s%s\n",
        options.trace_path.c_str(), trace.calls.size(),
        (unsigned long long)trace.frames, trace.chip_name.c_str(),
        chip_name.c_str(), options.fidelity.empty() ? "as recorded" : options.fidelity.c_str(),
        options.mode.empty() ? "" : ", mode ", options.mode.c_str());
    std::printf("%5s %10s %10s %6s %6s %6s %10s %10s %7s\n", "frame",
                "bytes_f32", "bytes_fix", "ratio", "lanes", "bits",
                "cycles_f32", "cycles_fix", "speedup");
    for (const ReplayFrame& f : result->frames) {
      const VPframestats& s = f.stats;
      std::printf(
          "%5llu %10llu %10llu %6.3f %6.3f %6.2f %10llu %10llu %7.3f\n",
          (unsigned long long)f.frame, (unsigned long long)s.float32_bus_bytes,
          (unsigned long long)s.bus_bytes, s.bus_bytes_ratio, s.lane_occupancy,
          s.bits_per_coordinate, (unsigned long long)s.float32_frame_cycles,
          (unsigned long long)s.frame_cycles, s.speedup);
    }
    std::printf(
        "%zu frames, %llu errors read by the client, %llu differing from the "
        "recording%s%s\n",
        result->frames.size(), (unsigned long long)result->errors,
        (unsigned long long)result->error_mismatches,
        result->first_mismatch.empty() ? "" : "; first: ",
        result->first_mismatch.c_str());
  }
  if (options.out_dir.empty()) return Status::Ok();
  if (mkdir(options.out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    return Status::Error("vpsim replay: cannot create output folder " +
                         options.out_dir + ": " + std::strerror(errno));
  }
  std::ofstream csv(options.out_dir + "/frames.csv");
  csv.precision(17);
  csv << "frame,draws,vertices,clipped,bus_bytes,float32_bus_bytes,bus_bytes_"
         "ratio,"
         "lane_occupancy,bit_utilisation,bits_per_coordinate,frame_cycles,"
         "float32_frame_cycles,speedup\n";
  for (const ReplayFrame& f : result->frames) {
    const VPframestats& s = f.stats;
    csv << f.frame << ',' << s.draws << ',' << s.vertices << ','
        << s.clipped_vertices << ',' << s.bus_bytes << ','
        << s.float32_bus_bytes << ',' << s.bus_bytes_ratio << ','
        << s.lane_occupancy << ',' << s.bit_utilisation << ','
        << s.bits_per_coordinate << ',' << s.frame_cycles << ','
        << s.float32_frame_cycles << ',' << s.speedup << '\n';
  }
  std::ofstream out(options.out_dir + "/frames.json");
  JsonWriter json(out);
  json.BeginObject();
  json.Field("trace", options.trace_path);
  json.Field("recorded_chip", trace.chip_name);
  json.Field("chip", chip_name);
  json.Field("fidelity", options.fidelity.empty() ? "as recorded" : options.fidelity);
  json.Field("mode",
             options.mode.empty() ? std::string("as recorded") : options.mode);
  json.Field("calls", uint64_t(trace.calls.size()));
  json.Field("client_errors", result->errors);
  json.Field("error_mismatches", result->error_mismatches);
  json.Key("frames");
  json.BeginArray();
  for (const ReplayFrame& f : result->frames) {
    json.BeginObject();
    json.Field("frame", f.frame);
    json.Field("bus_bytes", f.stats.bus_bytes);
    json.Field("float32_bus_bytes", f.stats.float32_bus_bytes);
    json.Field("bus_bytes_ratio", f.stats.bus_bytes_ratio);
    json.Field("lane_occupancy", f.stats.lane_occupancy);
    json.Field("bit_utilisation", f.stats.bit_utilisation);
    json.Field("bits_per_coordinate", f.stats.bits_per_coordinate);
    json.Field("frame_cycles", f.stats.frame_cycles);
    json.Field("float32_frame_cycles", f.stats.float32_frame_cycles);
    json.Field("speedup", f.stats.speedup);
    json.Key("stats");
    json.BeginObject();
    for (const auto& [name, value] : f.all_stats) json.Field(name, value);
    json.EndObject();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return Status::Ok();
}

}  // namespace vpsim
