#!/bin/bash
# Every refusal names the file, the line and the key (issue 14, part 4): each key line of
# every shipped scenario is mutated, in the file, to a value no key accepts ("bogus" for
# every key but the output path; "1e308", outside every physical range, for the numeric
# ones). Each mutant must exit 2 with "FILE:LINE: key 'section.key'" on stderr and write
# nothing. Usage: test_messages.sh AESIM SRCDIR
set -u
AESIM=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
cp -r "$SRC/scenarios/polars" "$SRC/scenarios/gusts" "$T/" 2> /dev/null

numeric_keys=" $("$AESIM" keys | awk '/\(range /{print $1}' | tr '\n' ' ') "

mutate() { # SCENARIO LINE SECTION KEY VALUE
  local sc=$1 line=$2 sec=$3 key=$4 value=$5 name
  name=$(basename "$sc" .ini)
  awk -v n="$line" -v v="$value" 'NR == n { sub(/=.*/, "= " v) } { print }' "$sc" > "$T/$name.ini"
  rm -f "$T/out.h5"
  timeout 20 "$AESIM" run "$T/$name.ini" -o "$T/out.h5" > /dev/null 2> "$T/stderr"
  local rc=$?
  if [ $rc -ne 2 ]; then bad "$name.ini:$line $sec.$key = $value: exit $rc: $(head -c 300 "$T/stderr")"; return; fi
  if ! grep -qF "$name.ini:$line: key '$sec.$key'" "$T/stderr"; then
    bad "$name.ini:$line $sec.$key = $value: message lacks '$name.ini:$line: key '$sec.$key'': $(head -c 300 "$T/stderr")"
    return
  fi
  if [ -e "$T/out.h5" ]; then bad "$name.ini:$line $sec.$key = $value: a file was written"; return; fi
  pass=$((pass + 1))
}

for sc in "$SRC"/scenarios/*.ini; do
  sec=""
  n=0
  while IFS= read -r l || [ -n "$l" ]; do
    n=$((n + 1))
    case "$l" in
      \[*\]*) sec=${l#[}; sec=${sec%%]*}; continue ;;
      [A-Za-z_]*=*) ;;
      *) continue ;;
    esac
    key=$(echo "${l%%=*}" | tr -d ' ')
    [ "$sec.$key" = output.path ] && continue # any text is a valid path
    mutate "$sc" "$n" "$sec" "$key" bogus
    case "$numeric_keys" in *" $key "*) mutate "$sc" "$n" "$sec" "$key" 1e308 ;; esac
  done < "$sc"
done

echo "$pass checks, $fail failed"
[ $fail -eq 0 ]
