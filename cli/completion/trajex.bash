# bash completion for trajex, installed as share/bash-completion/completions/trajex.
#
# Subcommands and options are read from `trajex --help` and `trajex SUBCOMMAND --help` each time
# a word is completed, so they are never out of step with the program that is run. Option values
# are completed from the choices the help lists ({seed,cartoon}); TEXT values and FILE arguments
# complete file names, numbers complete nothing.

# Prints the words of the section "Title:" of a CLI11 help text (indented lines up to the next
# unindented line). Option lines give their names (-o,--output → -o --output) and, for options
# that take a value, their type after a tab.
_trajex_help_section() {
  local title=$1 line
  local in_section=0
  while IFS= read -r line; do
    if [[ $line == "$title:" ]]; then
      in_section=1
    elif [[ $in_section == 1 && $line != " "* ]]; then
      in_section=0
    elif [[ $in_section == 1 && $line =~ ^\ \ ([^ ]+)(\ ([^ ]+))? ]]; then
      printf '%s\t%s\n' "${BASH_REMATCH[1]}" "${BASH_REMATCH[3]}"
    fi
  done
}

_trajex() {
  local cur=${COMP_WORDS[COMP_CWORD]}
  local prog=${COMP_WORDS[0]}
  prog=${prog/#\~/$HOME}
  COMPREPLY=()

  # The subcommand is the first word after the program that is not an option (trajex's own
  # options, --help and --version, take no value).
  local sub="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    if [[ ${COMP_WORDS[i]} != -* ]]; then
      sub=${COMP_WORDS[i]}
      break
    fi
  done

  local help names
  if [[ -z $sub ]]; then
    help=$("$prog" --help 2>/dev/null) || return 0
    if [[ $cur == -* ]]; then
      names=$(_trajex_help_section Options <<<"$help" | cut -f1 | tr ',' ' ')
    else
      names=$(_trajex_help_section Subcommands <<<"$help" | cut -f1)
    fi
    mapfile -t COMPREPLY < <(compgen -W "$names" -- "$cur")
    return 0
  fi

  help=$("$prog" "$sub" --help 2>/dev/null) || return 0
  local options
  options=$(_trajex_help_section Options <<<"$help")

  # The value of the option before the cursor: its choices, or file names for TEXT.
  local prev=${COMP_WORDS[COMP_CWORD - 1]}
  if [[ $prev == -* && $COMP_CWORD -gt 1 ]]; then
    local names_field type
    while IFS=$'\t' read -r names_field type; do
      if [[ ",$names_field," == *",$prev,"* ]]; then
        if [[ -z $type ]]; then
          break  # a flag: the cursor is at a new word
        elif [[ $type =~ \{([^}]*)\} ]]; then
          mapfile -t COMPREPLY < <(compgen -W "${BASH_REMATCH[1]//,/ }" -- "$cur")
        elif [[ $type == TEXT* ]]; then
          compopt -o filenames 2>/dev/null || :
          mapfile -t COMPREPLY < <(compgen -f -- "$cur")
        fi
        return 0
      fi
    done <<<"$options"
  fi

  if [[ $cur == -* ]]; then
    names=$(cut -f1 <<<"$options" | tr ',' ' ')
    mapfile -t COMPREPLY < <(compgen -W "$names" -- "$cur")
  elif [[ -n $(_trajex_help_section Positionals <<<"$help") ]]; then
    compopt -o filenames 2>/dev/null || :
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
  return 0
}

complete -F _trajex trajex
