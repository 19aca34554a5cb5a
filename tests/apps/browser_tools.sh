# Sourced by the browser tests after process_test.sh: checks that Debian's chromium,
# chromedriver and python3-selenium are there (scripts/setup.sh installs them) and sets
# browser_python. Debian's python3-selenium is in /usr/bin/python3's path only, not in another
# python3 (a pyenv one) that may come first on PATH.
browser_python=/usr/bin/python3
[ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] ||
  fail "/usr/bin/chromium and /usr/bin/chromedriver are needed (scripts/setup.sh installs them)"
"$browser_python" -c "import selenium" 2>/dev/null ||
  fail "python3-selenium is needed for $browser_python (scripts/setup.sh installs it)"
