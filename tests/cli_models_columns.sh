#!/bin/bash
# `chetayev models NAME`: every key's documentation starts in one column, for every model (the
# key used to be padded alone, so a longer section pushed its docs right).
prog="$1"
fail=0
for m in $("$prog" models | awk '{print $1}'); do
    cols=$("$prog" models "$m" | grep -E '^  \[' | awk '{ match($0, /^  \[[^]]*\] [^ ]+ +/); print RLENGTH }' | sort -u)
    if [ "$(echo "$cols" | wc -l)" -ne 1 ] || [ -z "$cols" ]; then
        echo "FAIL: $m: key docs start at columns $(echo $cols)"
        fail=1
    fi
done
exit $fail
