# Sourced by the command-line tools' end-to-end checks (check_stationary_point.sh, check_stationary_path.sh), with
# $tool set to the tool under test: fail, expect and refuse, which record any failure in $status.
status=0
fail() {
  echo "FAIL: $*"
  status=1
}
# expect NAME "ARGS..." LINE...: the yaml output of the tool on ARGS contains every LINE, as a fixed line, or with
# match=regex as an extended regular expression for the whole line.
expect() {
  local name="$1" out
  shift
  local -a args
  eval "args=($1)"
  shift
  if ! out="$("$tool" "${args[@]}" --format yaml 2>&1)"; then
    fail "$name: exit status $?: $out"
    return
  fi
  local missing=0 line found
  for line in "$@"; do
    if [ "${match:-fixed}" = regex ]; then
      grep -qE -- "^$line\$" <<<"$out" && found=1 || found=0
    else
      grep -qxF -- "$line" <<<"$out" && found=1 || found=0
    fi
    [ "$found" -eq 1 ] || { fail "$name: no line '$line' in:
$out"; missing=1; }
  done
  [ "$missing" -eq 1 ] || echo "ok: $name"
}
# refuse NAME "ARGS..." WORDS: exit status 2 and a message containing WORDS.
refuse() {
  local name="$1" out code
  local -a args
  eval "args=($2)"
  out="$("$tool" "${args[@]}" 2>&1)"
  code=$?
  if [ "$code" -ne 2 ]; then
    fail "$name: exit status $code, expected 2: $out"
  elif ! grep -qF -- "$3" <<<"$out"; then
    fail "$name: the message does not say '$3': $out"
  else
    echo "ok: $name refused: $(head -n1 <<<"$out")"
  fi
}
