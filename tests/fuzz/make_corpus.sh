#!/usr/bin/env bash
# Generates the seed corpus of every fuzz target from the project's own files:
#   bash tests/fuzz/make_corpus.sh SOURCE_ROOT FUZZ_BUILD_DIR OUT_DIR [BUILT_TREE...]
# OUT_DIR/<target>/ gets the committed seeds (tests/fuzz/corpus/<target>/) and:
#   model_description  fixture XMLs, the modelDescription.xml of every .fmu found
#   archive            every fixture .fmu; our .fmu files without their (large) binaries
#   ssp                the .ssd files of tests/fixtures and examples, generated .ssd/.ssp
#                      (the paper's .ssp files without the FMUs inside)
#   input_csv          the CSV files of examples and the build trees' *_in.csv
#   fmu_state          states serialized by flm_fuzz_state_seeds (the plant's code), and
#                      OUT_DIR/fmu_state.dict with the header's tokens (GUID of this build)
# BUILT_TREE defaults to SOURCE_ROOT/build (the release tree, built before the fuzz stage in CI);
# without it the committed seeds and the source files are used alone.
set -euo pipefail
src=$(cd "$1" && pwd)
fuzz_build=$(cd "$2" && pwd)
out=$3
shift 3
trees=("$@")
[ ${#trees[@]} -gt 0 ] || trees=("$src/build")

targets=(model_description archive ssp input_csv fmu_state)
rm -rf "$out"
for t in "${targets[@]}"; do
  mkdir -p "$out/$t"
  if [ -d "$src/tests/fuzz/corpus/$t" ]; then
    cp "$src/tests/fuzz/corpus/$t"/* "$out/$t/" 2>/dev/null || true
  fi
done

# Copies FILE into target folder T under a name that keeps its origin readable.
add() {
  local t=$1 file=$2 name
  name=$(echo "${file#"$src"/}" | tr '/' '_')
  cp "$file" "$out/$t/$name"
}

# Built files, from the trees that exist (bounded: the same FMU appears in many places).
built_fmus=()
for tree in "${trees[@]}"; do
  [ -d "$tree" ] || continue
  while IFS= read -r f; do built_fmus+=("$f"); done < <(
    find "$tree/fmus" "$tree/tests" -maxdepth 6 -name '*.fmu' -size -16M 2>/dev/null | sort | head -40)
done

# model_description
while IFS= read -r f; do add model_description "$f"; done < <(
  find "$src/tests/fixtures" -name 'modelDescription.xml*' | sort)
for fmu in "${built_fmus[@]}"; do
  name=$(basename "$fmu" .fmu)
  unzip -p "$fmu" modelDescription.xml > "$out/model_description/built_$name.xml" 2>/dev/null ||
    rm -f "$out/model_description/built_$name.xml"
done

# archive: small FMUs as they are, large ones without binaries (the reader only copies them).
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for fmu in "${built_fmus[@]}"; do
  name=$(basename "$fmu" .fmu)
  if [ "$(stat -c %s "$fmu")" -le 65536 ]; then
    cp "$fmu" "$out/archive/built_$name.fmu"
  else
    cp "$fmu" "$work/$name.fmu"
    zip -q -d "$work/$name.fmu" 'binaries/*' > /dev/null 2>&1 || true
    cp "$work/$name.fmu" "$out/archive/slim_$name.fmu"
  fi
done

# ssp
while IFS= read -r f; do add ssp "$f"; done < <(
  find "$src/tests/fixtures" "$src/examples" -name '*.ssd' -o -name '*.ssd.in' | sort)
for tree in "${trees[@]}"; do
  [ -d "$tree" ] || continue
  for dir in "$tree/tests" "$tree/examples"; do
    while IFS= read -r f; do
      name=$(basename "$f")
      cp "$f" "$work/$name"
      zip -q -d "$work/$name" 'resources/*' > /dev/null 2>&1 || true
      cp "$work/$name" "$out/ssp/built_$name"
    done < <(find "$dir" -maxdepth 6 -name '*.ssp' 2>/dev/null | sort | head -4)
  done
  while IFS= read -r f; do cp "$f" "$out/ssp/built_$(basename "$f")"; done < <(
    find "$tree/tests" -maxdepth 6 -name '*.ssd' -size -64k 2>/dev/null | sort | head -10)
done

# input_csv
while IFS= read -r f; do add input_csv "$f"; done < <(find "$src/examples" -name '*.csv' -size -64k | sort)
for tree in "${trees[@]}"; do
  [ -d "$tree" ] || continue
  while IFS= read -r f; do cp "$f" "$out/input_csv/built_$(basename "$f")"; done < <(
    find "$tree" -maxdepth 8 -name '*_in.csv' -size -64k 2>/dev/null | sort | head -10)
done

# fmu_state
"$fuzz_build/tests/fuzz/bin/flm_fuzz_state_seeds" "$out/fmu_state" "$out/fmu_state.dict"

for t in "${targets[@]}"; do
  echo "corpus: $t: $(find "$out/$t" -type f | wc -l) seed files"
done
