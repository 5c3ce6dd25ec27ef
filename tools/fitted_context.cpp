#include "tools/fitted_context.h"

#include <memory>

#include "api/context.h"
#include "fit/fitted_level.h"
#include "fit/model_file.h"

namespace vpsim {

Status UseFittedLevel(VPcontext* context, const std::string& model_path) {
  fit::ThroughputModel model;
  if (Status s = fit::ReadModelFile(model_path, &model); !s.ok()) return s;
  // vp.h's VPcontext is the API's Context (api/vp.cpp).
  Context* c = reinterpret_cast<Context*>(context);
  auto level =
      std::make_shared<fit::FittedLevel>(model, c->driver().chip().config());
  c->SetFramePredictor(
      [level](std::span<const uint8_t> stream,
              const std::vector<StatValue>& driver_stats,
              std::vector<StatValue>* stats) {
        return level->PredictFrame(stream, driver_stats, stats);
      });
  return Status::Ok();
}

}  // namespace vpsim
