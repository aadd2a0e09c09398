#!/usr/bin/env bash
# tools/completion.sh EXE NAME — prints a bash completion script for one
# flexode executable: its options (every --word of `EXE --help`) and, after
# --set, its parameter keys (the first column of `EXE --help-keys`) followed
# by "=". Run at install time (cmake/install.cmake); the output goes to
# share/bash-completion/completions/NAME.
set -euo pipefail
exe=$1 name=$2
opts=$("$exe" --help 2>/dev/null | grep -o -- '--[a-z][a-z0-9-]*' | sort -u | tr '\n' ' ')
keys=$("$exe" --help-keys 2>/dev/null | awk '/^  [a-z]/ {print $1}' | sort -u | tr '\n' ' ' || true)
fn=_$(echo "$name" | tr -c 'a-zA-Z0-9\n' '_')
cat <<EOS
# bash completion for $name (generated from --help and --help-keys by tools/completion.sh)
$fn() {
    local cur prev
    cur=\${COMP_WORDS[COMP_CWORD]}
    prev=\${COMP_WORDS[COMP_CWORD-1]}
    case \$prev in
        --set)
            compopt -o nospace 2>/dev/null
            COMPREPLY=( \$(compgen -S = -W "$keys" -- "\$cur") )
            return ;;
        --config|--out)
            compopt -o filenames 2>/dev/null
            COMPREPLY=( \$(compgen -f -- "\$cur") )
            return ;;
    esac
    COMPREPLY=( \$(compgen -W "$opts" -- "\$cur") )
}
complete -F $fn $name
EOS
