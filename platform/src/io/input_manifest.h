// The inputs of a result, item by item: what a fingerprint is made of, kept
// so that a refusal can say what changed rather than that a hash differs.
#ifndef BIS_HOST_IO_INPUT_MANIFEST_H_
#define BIS_HOST_IO_INPUT_MANIFEST_H_

#include <string>
#include <vector>

#include "bis/result.pb.h"

namespace bis::host {

/// One input of a result: `what` names it ("host", "experiment",
/// "scenario 'NAME'", "controller 'NAME' library", "robot 'NAME' version",
/// "controller 'NAME' data PATH", ...) and `value` is its content hash or
/// version. Names are unique within a manifest.
struct InputItem {
  std::string what;
  std::string value;
  bool operator==(const InputItem& o) const {
    return what == o.what && value == o.value;
  }
};
using InputManifest = std::vector<InputItem>;

/// The manifest as a provenance stores it (Provenance.inputs), and back.
void store_manifest(const InputManifest& manifest,
                    bis::v1::Provenance* provenance);
InputManifest stored_manifest(const bis::v1::Provenance& provenance);

/// The manifest as text, one "what<TAB>value" line per item (the journal's
/// header), and back; parse_manifest returns false on a malformed text.
std::string manifest_text(const InputManifest& manifest);
bool parse_manifest(const std::string& text, InputManifest* manifest);

/// The value of item `what`, or nullptr.
const std::string* find_input(const InputManifest& manifest,
                              const std::string& what);

/// One line naming what differs from `before` to `now` ("controller 'pyc'
/// data /w/ctrl.py: sha1:ab12..., now sha1:cd34...", "scenario 's1': new"),
/// with "(and N more)" when several differ; empty when they are equal.
/// With `shared_only`, only items both name are compared (a contender's
/// result shares the track's world, not its controllers).
std::string manifest_change(const InputManifest& before,
                            const InputManifest& now, bool shared_only = false);

}  // namespace bis::host

#endif  // BIS_HOST_IO_INPUT_MANIFEST_H_
