#pragma once
// The git revision the binary was built from (`git describe --always --dirty
// --tags`, "unknown" outside a git checkout), for metrics.json and `asaa
// --version`; defined in a source the build writes (cmake/AsaaRevision.cmake).

namespace asaa {
const char* GitRevision();
}  // namespace asaa
