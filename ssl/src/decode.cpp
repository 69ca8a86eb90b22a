#include "navbench/ssl/decode.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/unknown_field_set.h>

#include <climits>

namespace navbench::ssl {

namespace pb = google::protobuf;

namespace {

std::optional<std::string> unknownIn(const pb::Message& message, const std::string& path,
                                     const std::string& skip_field) {
  const pb::Reflection* reflection = message.GetReflection();
  const pb::UnknownFieldSet& unknown = reflection->GetUnknownFields(message);
  if (!unknown.empty()) {
    return path + (path.empty() ? "" : ".") + "#" + std::to_string(unknown.field(0).number());
  }
  std::vector<const pb::FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const pb::FieldDescriptor* field : fields) {
    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    if (path.empty() && field->name() == skip_field) continue;
    const std::string name = path + (path.empty() ? "" : ".") + field->name();
    if (field->is_repeated()) {
      for (int i = 0; i < reflection->FieldSize(message, field); ++i) {
        auto found = unknownIn(reflection->GetRepeatedMessage(message, field, i),
                               name + "[" + std::to_string(i) + "]", "");
        if (found) return found;
      }
    } else if (auto found = unknownIn(reflection->GetMessage(message, field), name, "")) {
      return found;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> firstUnknownField(const pb::Message& message,
                                             const std::string& skip_field) {
  return unknownIn(message, "", skip_field);
}

std::optional<Problem> decodeInto(pb::Message& message, const void* data, std::size_t size,
                                  const std::string& what, Strictness strictness) {
  message.Clear();
  const std::string type = message.GetDescriptor()->name();
  if (size > static_cast<std::size_t>(INT_MAX) ||
      !message.ParsePartialFromArray(data, static_cast<int>(size))) {
    return Problem{what + ":undecodable", std::to_string(size) + " bytes on " + what +
                                              " are no protobuf " + type +
                                              " (garbage or cut short)"};
  }
  if (!message.IsInitialized()) {
    return Problem{what + ":missing_required",
                   std::to_string(size) + " bytes on " + what + " parse, but as a " + type +
                       " they lack required field(s) " + message.InitializationErrorString() +
                       " (another message type?)"};
  }
  if (strictness == Strictness::kStrict) {
    // The simulator configuration is answered as unsupported whatever it holds.
    const std::string skip = type == "SimulatorCommand" ? "config" : "";
    if (auto path = firstUnknownField(message, skip)) {
      return Problem{what + ":wrong_type", std::to_string(size) + " bytes on " + what +
                                               " carry field " + *path + ", which a " + type +
                                               " does not have (another message type?)"};
    }
  }
  return std::nullopt;
}

}  // namespace navbench::ssl
