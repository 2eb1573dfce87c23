# bash completion for elevsim. The commands come from `elevsim --help` and a command's options
# from `elevsim <command> --help` at completion time, so they follow the binary in use.
_elevsim()
{
    local cur=${COMP_WORDS[COMP_CWORD]} exe=${COMP_WORDS[0]} sub
    if [ "$COMP_CWORD" -eq 1 ]; then
        COMPREPLY=($(compgen -W "$("$exe" --help 2>/dev/null |
            sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p') --help --version" -- "$cur"))
        return
    fi
    if [ "${cur#-}" != "$cur" ]; then
        sub=${COMP_WORDS[1]}
        [ "$sub" = sweep ] && [ "${COMP_WORDS[2]}" = discharge ] && sub="sweep discharge"
        COMPREPLY=($(compgen -W "$("$exe" $sub --help 2>/dev/null |
            grep -o -- '--[A-Za-z][A-Za-z0-9-]*' | sort -u) --version" -- "$cur"))
        return
    fi
    COMPREPLY=($(compgen -f -- "$cur"))
}
complete -o filenames -F _elevsim elevsim
