// Test helper (include only from *_test.cc): a MAT file's variables as scipy.io.loadmat reads
// them (Debian's python3-scipy; scripts/install-deps), and as MatFile reads them, in one text
// form, so that a test can hold posebench's reader and writer against a reader it did not write.
// One line per variable, in file order:
//   numeric: `name class AxB: v1 v2 ...` (values column-major, printf "%.17g")
//   char or cell of strings: `name char: "s1" "s2"` (MatFile::ReadStrings' rules)
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "loaders/mat/mat_file.h"

namespace posebench::testing_support {

// A Python 3 that imports scipy.io ("python3", then Debian's /usr/bin/python3), or nullopt.
inline const std::optional<std::string>& ScipyPython() {
  static const std::optional<std::string> python = []() -> std::optional<std::string> {
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
      const std::string command = fmt::format("{} -c 'import scipy.io' >/dev/null 2>&1", candidate);
      if (std::system(command.c_str()) == 0) return candidate;
    }
    return std::nullopt;
  }();
  return python;
}

inline constexpr char kSkipMessage[] =
    "scipy is not installed (apt-get install python3-scipy, or scripts/install-deps): the check "
    "against scipy.io.loadmat is skipped";

// The description by scipy.io.loadmat; "scipy failed: ..." when loadmat raised. Needs
// ScipyPython().
inline std::string DescribeWithScipy(const std::string& path) {
  static constexpr char kScript[] = R"(import sys
import scipy.io

def rows(a):
    m, n = a.shape
    if m == 1 or n == 1:
        return [''.join(a.flatten(order='F'))]
    return [''.join(a[r, :]).rstrip(' ') for r in range(m)]

def cell_string(e):
    if e.size == 0:
        return ''
    (s,) = rows(e)
    return s

names = {'float64': 'double', 'float32': 'single'}
for name, v in scipy.io.loadmat(sys.argv[1], chars_as_strings=False).items():
    if name.startswith('__'):
        continue
    if v.dtype.kind == 'U':
        print(name + ' char:' + ''.join(' "%s"' % s for s in rows(v)))
    elif v.dtype.kind == 'O':
        print(name + ' char:' + ''.join(' "%s"' % cell_string(e) for e in v.flatten(order='F')))
    else:
        head = '%s %s %s:' % (name, names.get(v.dtype.name, v.dtype.name),
                              'x'.join(str(d) for d in v.shape))
        print(head + ''.join(' %.17g' % float(x) for x in v.flatten(order='F')))
)";
  const std::string script = path + ".describe.py";
  std::ofstream(script) << kScript;
  const std::string command = fmt::format("{} '{}' '{}' 2>&1", *ScipyPython(), script, path);
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    if (::pclose(pipe) != 0) out = "scipy failed: " + out;
  }
  return out;
}

// The same description by MatFile.
inline std::string DescribeWithMatFile(const std::string& path) {
  MatFile file = MatFile::Open(path);
  std::string out;
  for (const std::string& name : file.VariableNames()) {
    const MatClass mat_class = file.ClassOf(name);
    if (mat_class == MatClass::kChar || mat_class == MatClass::kCell) {
      out += name + " char:";
      for (const std::string& s : file.ReadStrings(name)) out += " \"" + s + "\"";
    } else {
      const MatArray array = file.ReadNumeric(name);
      out += fmt::format("{} {} {}:", name, MatClassName(array.mat_class), array.DimsString());
      for (double v : array.values) out += fmt::format(" {:.17g}", v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace posebench::testing_support
