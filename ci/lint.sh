#!/usr/bin/env bash
# Static checks, reported as JUnit test cases (so catkin_test_results counts them with the tests):
#   catkin_lint -W2 --strict --offline, one case per package;
#   clang-format against the repository's .clang-format, one case per package.
# Results go to $1 (default build/lint_results). Exit status: 0 if all clean.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"
out="${1:-$WS/build/lint_results}"
mkdir -p "$out"
xml_escape()
{
  python3 -c 'import sys, xml.sax.saxutils as s; print(s.escape(sys.stdin.read()))'
}
write_case()  # suite name ok message
{
  local suite="$1" name="$2" ok="$3" msg="$4" file="$out/$1-$2.xml"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    if [ "$ok" = 1 ]; then
      echo "<testsuite name=\"$suite\" tests=\"1\" failures=\"0\" errors=\"0\"><testcase classname=\"$suite\" name=\"$name\"/></testsuite>"
    else
      echo "<testsuite name=\"$suite\" tests=\"1\" failures=\"1\" errors=\"0\"><testcase classname=\"$suite\" name=\"$name\"><failure message=\"$suite found problems\">$(printf '%s' "$msg" | xml_escape)</failure></testcase></testsuite>"
    fi
  } > "$file"
}
status=0
for pkg_xml in src/*/package.xml; do
  dir=$(dirname "$pkg_xml")
  pkg=$(basename "$dir")
  if msg=$(ROS_PACKAGE_PATH="$WS/src" catkin_lint -W2 --strict --offline --quiet "$dir" 2>&1); then
    write_case catkin_lint "$pkg" 1 ""
  else
    echo "catkin_lint: $pkg:"; echo "$msg"
    write_case catkin_lint "$pkg" 0 "$msg"; status=1
  fi
  mapfile -t files < <(find "$dir" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.hpp' -o -name '*.cc' -o -name '*.ino' \) | sort)
  if [ ${#files[@]} -gt 0 ]; then
    if msg=$(clang-format --style=file --dry-run --Werror "${files[@]}" 2>&1); then
      write_case clang_format "$pkg" 1 ""
    else
      echo "clang-format: $pkg:"; echo "$msg" | head -40
      write_case clang_format "$pkg" 0 "$msg"; status=1
    fi
  fi
done
exit $status
