#!/usr/bin/env bash
# scene_schema.sh SCENE_VERDICT MODEL: docs/scene.schema.json and the scene parser agree.
#  - Every shipped scene (assets/scenes/*.json) and every test scene (tests/data/**/*.json but the
#    files listed in not_scenes) is valid against the schema (ajv, JSON Schema draft 2020-12, strict
#    mode) and accepted by the parser.
#  - Every file of tests/bad_inputs/scene/ is refused by the parser, and by the validator: the
#    files of not_json cannot be read as JSON at all (ajv exits 2 on them), every other one is
#    invalid against the schema, except those of beyond_schema, which must stay valid (their rule
#    cannot be written in JSON Schema; the reason is listed with each), so a rule that the schema
#    comes to state, or a bad input that it lets through unlisted, fails this test.
# The parser's verdict is SCENE_VERDICT's (tests/app/scene_verdict.cpp: load_scene and the
# placement, with MODEL's style names). Exits 77 (skipped) when node or ajv-cli is not installed
# (tools/setup puts it in the project's .npm-tools/); 1 on any disagreement.
set -u
verdict_tool=$1; model=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
schema=$root/docs/scene.schema.json
ajv=$root/.npm-tools/node_modules/.bin/ajv
if ! command -v node >/dev/null || [ ! -x "$ajv" ]; then
  echo "skipped: node or ajv-cli is not installed (tools/setup installs ajv-cli into .npm-tools/; it needs the npm registry)"
  exit 77
fi

# JSON files under tests/data that are not scenes.
not_scenes=(learn_smoke.json learn_map_folder.json)
# Bad inputs that are not JSON: the validator cannot read them.
not_json=(empty.json truncated.json trailing_comma.json nan_literal.json binary_garbage.json syntax_error.json)
# Bad inputs the schema accepts: file<TAB>why JSON Schema cannot state the rule.
beyond_schema=$(cat <<'LIST'
duplicate_key.json	a repeated key: the validator sees the parsed object, which keeps one of them
duplicate_top_key.json	a repeated key: the validator sees the parsed object, which keeps one of them
unknown_style.json	style names come from the model the scene runs on, not from the format
blend_unknown_style.json	style names come from the model the scene runs on, not from the format
turn_style_unknown.json	style names come from the model the scene runs on, not from the format
points_count_mismatch.json	an array's length equal to another field's value (the group's count)
pair_out_of_range.json	an index below the scene's total character count, a sum over the groups
camera_follow_character_out_of_range.json	an index below the scene's total character count, a sum over the groups
pair_self.json	two array elements that must differ (no comparison between values)
emotion_overlap.json	each change starting after the previous one's at + over (arithmetic across elements)
camera_not_increasing.json	key times increasing from element to element (no comparison between values)
camera_coincident.json	a distance between two points (position and target)
camera_follow_offset_on_target.json	a distance between two points (offset and the look-at point)
random_too_small.json	whether the crowd fits its rectangle, computed from count, size and spacing
range_seed_beyond_uint64.json	a seed of 2^64: the validator reads numbers as doubles, where 2^64 equals the maximum 2^64 - 1
LIST
)

cd "$root" || exit 1
good=(assets/scenes/*.json)
while IFS= read -r f; do
  case " ${not_scenes[*]} " in *" $(basename "$f") "*) continue ;; esac
  good+=("$f")
done < <(find tests/data -name '*.json' | sort)
bad=(tests/bad_inputs/scene/*.json)
failed=0
fail() { echo "FAIL $*"; failed=$((failed + 1)); }
listed() { case " $2 " in *" $1 "*) return 0 ;; esac; return 1; }
beyond_names=" $(printf '%s\n' "$beyond_schema" | cut -f1 | tr '\n' ' ') "
for name in ${beyond_names} "${not_json[@]}"; do
  [ -f "tests/bad_inputs/scene/$name" ] || fail "$name is listed but not in tests/bad_inputs/scene/"
done

# The parser's verdicts.
declare -A parser
while IFS= read -r line; do
  f=${line#* }; f=${f%%: *}
  parser[$f]=${line%% *}
done < <("$verdict_tool" "$model" "${good[@]}" "${bad[@]}")

# The validator's: one run over every file it can read (it stops at the first it cannot).
ajv_args=(validate --spec=draft2020 --strict=true --strict-required=false --errors=line -s "$schema")
declare -A schema_says
readable=()
for f in "${good[@]}" "${bad[@]}"; do
  listed "$(basename "$f")" "${not_json[*]}" && [[ $f == tests/bad_inputs/* ]] && continue
  readable+=(-d "$f")
done
out=$("$ajv" "${ajv_args[@]}" "${readable[@]}" 2>&1)
rc=$?
[ "$rc" -le 1 ] || { fail "ajv exited $rc:"; printf '%s\n' "$out" | grep -v '^\[' | sed 's/^/    /'; }
while IFS= read -r line; do
  case "$line" in *" valid"|*" invalid") schema_says[${line% *}]=${line##* } ;; esac
done <<< "$out"
for name in "${not_json[@]}"; do
  f=tests/bad_inputs/scene/$name
  "$ajv" "${ajv_args[@]}" -d "$f" >/dev/null 2>&1
  rc=$?
  if [ "$rc" = 2 ]; then schema_says[$f]=unreadable; else schema_says[$f]="readable (exit $rc)"; fi
done

for f in "${good[@]}"; do
  [ "${parser[$f]:-none}" = accepted ] ||
    fail "$f: the parser does not accept it (${parser[$f]:-no verdict}; not a scene? list it in not_scenes)"
  [ "${schema_says[$f]:-none}" = valid ] || fail "$f: not valid against the schema (${schema_says[$f]:-no verdict})"
done
for f in "${bad[@]}"; do
  name=$(basename "$f")
  [ "${parser[$f]:-none}" = refused ] || fail "$f: the parser does not refuse it (${parser[$f]:-no verdict})"
  s=${schema_says[$f]:-no verdict}
  if listed "$name" "${not_json[*]}"; then
    [ "$s" = unreadable ] || fail "$f: listed as not JSON, but the validator reads it: $s"
  elif listed "$name" "$beyond_names"; then
    [ "$s" = valid ] || fail "$f: listed as beyond the schema, but the schema refuses it now ($s): take it off beyond_schema"
  else
    [ "$s" = invalid ] || fail "$f: the parser refuses it, the schema does not ($s)"
  fi
done
if [ "$failed" -gt 0 ]; then
  printf '%s\n' "$out" | sed 's/^/    ajv: /'
  echo "$failed disagreements between docs/scene.schema.json and the scene parser"
  exit 1
fi
beyond_count=$(printf '%s\n' "$beyond_schema" | wc -l)
echo "ok: ${#good[@]} scenes valid and accepted; ${#bad[@]} bad inputs refused by the parser and by the validator:" \
     "${#not_json[@]} not JSON, $(( ${#bad[@]} - ${#not_json[@]} - beyond_count )) invalid against the schema," \
     "$beyond_count valid against it because JSON Schema cannot state their rule:"
printf '%s\n' "$beyond_schema" | sed 's/\t/: /; s/^/    /'
