#pragma once
// Decoding league packets from the network or a log as values: bytes that are no valid
// message of the expected type come back as a Problem, never as an exception or a crash.
//
// Three kinds, so the counters say what arrived:
//   undecodable       not protobuf at all, or cut short (a truncated datagram or record)
//   missing_required  protobuf, but a required field is absent: usually another message type
//   wrong_type        (strict decoding only) it parsed, but carries fields this type does not
//                     have, at any depth: a valid message of another type sent to this port
//
// Strict decoding is for the ports navbench acts on (robot control, simulator control): a
// message there that has unknown fields is far likelier to be the wrong message than a
// newer protocol version. Vision and referee packets are decoded leniently, because real
// senders add fields navbench does not read (camera models, game events).

#include <google/protobuf/message.h>

#include <cstddef>
#include <optional>
#include <string>

#include "navbench/ssl/types.hpp"

namespace navbench::ssl {

enum class Strictness { kLenient, kStrict };

/// Parses `size` bytes into `message` (cleared first). nullopt on success; otherwise the
/// problem, with kind "<what>:undecodable", "<what>:missing_required" or "<what>:wrong_type".
std::optional<Problem> decodeInto(google::protobuf::Message& message, const void* data,
                                  std::size_t size, const std::string& what, Strictness strictness);

/// The path of the first unknown field in `message` or any message inside it
/// ("control.teleport_robot[0].#12"), or nullopt when it has none. `skip_field` names a
/// top-level field whose contents are not inspected (empty: none).
std::optional<std::string> firstUnknownField(const google::protobuf::Message& message,
                                             const std::string& skip_field = "");

}  // namespace navbench::ssl
