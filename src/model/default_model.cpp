#include "model/default_model.h"

#include <string>

#include "core/embedded_data.h"
#include "core/error.h"
#include "model/model_file.h"

namespace vocalip {

const UnitModel& default_model() {
  static const UnitModel model = [] {
    auto bytes = embedded_file(kDefaultModelName);
    if (!bytes)
      throw Error(std::string("this vocalip was built without a default model (data/") + kDefaultModelName +
                  " was missing at build time): give a model file, or retrain it with scripts/train_default_model.sh and rebuild");
    return parse_model(*bytes, std::string("the built-in default model (data/") + kDefaultModelName + ")");
  }();
  return model;
}

}  // namespace vocalip
