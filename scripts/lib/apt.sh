# Sourced by the test scripts that need Debian packages (Neovim, Chromium, the headers
# code-server's native modules build against). CI runs as root with apt-get; elsewhere the
# scripts say what is missing instead of installing it.

# Installs the Debian packages named that are not installed yet, when this is root with
# apt-get (apt's lists are refreshed once if a package is not found). Returns non-zero if any
# package is still missing afterwards.
apt_install() {
  local missing=() package
  for package in "$@"; do
    dpkg -s "$package" >/dev/null 2>&1 || missing+=("$package")
  done
  [ ${#missing[@]} = 0 ] && return 0
  if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "missing Debian packages: ${missing[*]} (apt-get needs root)" >&2
    return 1
  fi
  echo "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # Other builds may hold dpkg's lock for a while: wait for it rather than fail.
  local apt=(apt-get -o DPkg::Lock::Timeout=300)
  "${apt[@]}" install -y "${missing[@]}" >/dev/null ||
    { "${apt[@]}" update >/dev/null && "${apt[@]}" install -y "${missing[@]}" >/dev/null; } || {
    echo "apt-get could not install ${missing[*]}" >&2
    return 1
  }
}
