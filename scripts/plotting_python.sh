# Sourced by the experiment scripts: sets `python` to an interpreter with
# numpy and matplotlib ($PYTHON if set, else python3 or /usr/bin/python3),
# or to "" when there is none.
python=${PYTHON:-}
if [ -z "$python" ]; then
  for candidate in python3 /usr/bin/python3; do
    if "$candidate" -c "import matplotlib, numpy" 2>/dev/null; then
      python=$candidate
      break
    fi
  done
fi
