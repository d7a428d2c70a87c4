#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

# Pinned test environments, one per supported Blender (requirements/blender-X.Y.txt).
#
#   tools/testenv.sh run X.Y [PYTHON ARGS...]   run the environment's python in this tree
#   tools/testenv.sh path X.Y                   create it if needed, print its python
#                                               (only for an environment on this machine)
#   tools/testenv.sh describe X.Y               one line: Blender, Python, numpy, where
#
# An environment is a virtual environment made from the Python its requirements file
# names ("# python: 3.13"). That Python is taken from PATH or pyenv; where this machine
# has none (or CG_GEOMETRY_CHROOT=1), a Debian root made with debootstrap provides it
# (3.11: bookworm, 3.13: trixie) and the command runs there with chroot, this tree
# bind-mounted at the same path. Everything is cached under $CG_GEOMETRY_CACHE
# (default ~/.cache/cg-geometry), keyed by the contents of the requirements file and of
# the files it includes ("-r farm.txt", beside it), and built under a lock so parallel
# runs share one copy.
set -euo pipefail

ROOT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${CG_GEOMETRY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cg-geometry}"
MIRROR="${CG_GEOMETRY_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
# What bpy needs besides Python: the X11/GL libraries it links to, and CA certificates;
# git and make for the tests that check the repository and its Makefile.
ROOT_PACKAGES="ca-certificates,git,make,libx11-6,libxrender1,libxfixes3,libxi6,libxkbcommon0,libxxf86vm1,libsm6,libice6,libxext6,libgl1,libegl1"

say() { echo "testenv: $*" >&2; }
die() { say "$*"; exit 1; }

requirements_of() {
    local file="$ROOT_DIR/requirements/blender-$1.txt"
    [[ -f $file ]] || die "no environment for Blender '$1' (requirements/blender-*.txt: $(
        cd "$ROOT_DIR/requirements" && ls blender-*.txt | sed 's/blender-\(.*\)\.txt/\1/' | tr '\n' ' '))"
    echo "$file"
}

# The files requirements file $1 includes with "-r NAME" (NAME beside it), one a line.
included_of() {
    local name
    sed -n 's/^-r *\([^ #]*\).*/\1/p' "$1" | while read -r name; do
        echo "$(dirname "$1")/$name"
    done
}

python_version_of() {
    sed -n 's/^# python: *\([0-9.]*\).*/\1/p' "$1" | head -n 1
}

# A working interpreter for version $1 on this machine (with venv and ensurepip), or nothing.
host_python() {
    local version=$1 candidate
    [[ ${CG_GEOMETRY_CHROOT:-0} == 1 ]] && return 0
    for candidate in "$(command -v "python$version" || true)" \
        "${PYENV_ROOT:-$HOME/.pyenv}"/versions/"$version".*/bin/"python$version" \
        /usr/bin/"python$version" /usr/local/bin/"python$version"; do
        [[ -x $candidate ]] || continue
        if "$candidate" -c "import sys, venv, ensurepip; assert sys.version_info[:2] == tuple(map(int, '$version'.split('.')))" 2>/dev/null; then
            echo "$candidate"
            return 0
        fi
    done
}

debian_suite_of() {
    case $1 in
        3.11) echo bookworm ;;
        3.13) echo trixie ;;
        *) die "no Debian release with Python $1 is known to tools/testenv.sh" ;;
    esac
}

# The packages of the root for Python $1: bookworm's python3.11-venv needs python3-distutils,
# which debootstrap's resolver does not pull in by itself.
root_packages_of() {
    local packages="python$1,python$1-venv,$ROOT_PACKAGES"
    [[ $1 == 3.11 ]] && packages+=",python3-distutils"
    echo "$packages"
}

key_of() { cat "$@" | sha256sum | cut -c1-12; }

# Run "$@" holding the lock of cache entry $1 (creation is done once, by one process).
locked() {
    local name=$1
    shift
    mkdir -p "$CACHE"
    (
        flock 9
        "$@"
    ) 9>"$CACHE/.lock-$name"
}

make_venv() { # make_venv PYTHON VENV REQUIREMENTS [PREFIX...]: build the venv at VENV
    local python=$1 venv=$2 requirements=$3
    shift 3
    [[ -f ${ROOT_PREFIX:-}$venv/.complete ]] && return 0
    say "creating $venv (Python $("$@" "$python" -c 'import platform; print(platform.python_version())'), $(grep -m1 '^bpy==' "$requirements")): a few minutes, once"
    rm -rf "${ROOT_PREFIX:-}$venv"
    "$@" "$python" -m venv "$venv"
    cp "$requirements" "${ROOT_PREFIX:-}$venv/requirements.txt"
    # shellcheck disable=SC2046 # one included file a line, none with spaces
    [[ -z $(included_of "$requirements") ]] || cp $(included_of "$requirements") "${ROOT_PREFIX:-}$venv/"
    "$@" "$venv/bin/python" -m pip install --quiet --no-input --disable-pip-version-check \
        -r "$venv/requirements.txt"
    touch "${ROOT_PREFIX:-}$venv/.complete"
    say "ready: $venv"
}

make_root() { # make_root SUITE ROOT PYTHON: a minimal Debian root with that Python
    local suite=$1 root=$2 python=$3
    [[ -f $root/.complete ]] && return 0
    local debootstrap
    debootstrap="$(command -v debootstrap || echo /usr/sbin/debootstrap)"
    if [[ ! -x $debootstrap ]]; then
        command -v apt-get >/dev/null || die "Python $python is missing and so is debootstrap: install either"
        say "installing debootstrap with apt-get"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap >/dev/null
        debootstrap=/usr/sbin/debootstrap
    fi
    [[ $(id -u) == 0 ]] || die "Python $python is missing; building a Debian root for it needs root"
    say "Python $python is not on this machine: building a Debian $suite root at $root (minutes, once)"
    mkdir -p "$(dirname "$root")"
    rm -rf "$root.partial"
    "$debootstrap" --variant=minbase \
        --include="$(root_packages_of "$python")" \
        "$suite" "$root.partial" "$MIRROR" >"$root.partial.log" 2>&1 ||
        die "debootstrap failed, see $root.partial.log"
    mv "$root.partial.log" "$root.partial/debootstrap.log"
    mv "$root.partial" "$root"
    touch "$root/.complete"
    say "ready: $root"
}

# The host's CA bundle and resolver (pip in the root trusts what the host trusts), and
# /etc/mtab, where Blender lists the mounted file systems.
refresh_root_files() {
    local root=$1 bundle
    for bundle in /etc/ssl/certs/ca-certificates.crt /etc/pki/tls/certs/ca-bundle.crt; do
        if [[ -f $bundle ]]; then
            cp "$bundle" "$root/etc/ssl/host-ca-bundle.crt"
            break
        fi
    done
    cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
    [[ -e $root/etc/mtab || -L $root/etc/mtab ]] || ln -s ../proc/self/mounts "$root/etc/mtab"
}

# Run "$@" (absolute paths inside the root) in ROOT, with this tree at the same path.
in_root() {
    local root=$1
    shift
    local -a environment=(HOME=/root LANG=C.UTF-8 PATH=/usr/local/bin:/usr/bin:/bin
        PIP_CERT=/etc/ssl/host-ca-bundle.crt PIP_DISABLE_PIP_VERSION_CHECK=1)
    local name
    for name in http_proxy https_proxy no_proxy HTTP_PROXY HTTPS_PROXY NO_PROXY \
        PIP_INDEX_URL PIP_EXTRA_INDEX_URL PIP_DEFAULT_TIMEOUT CI \
        CG_GEOMETRY_FUZZ_EXAMPLES PYTEST_ADDOPTS; do
        [[ -n ${!name:-} ]] && environment+=("$name=${!name}")
    done
    # The repository's git directory, when it lies outside the tree (a git worktree).
    local git_dir
    git_dir="$(git -C "$ROOT_DIR" rev-parse --path-format=absolute --git-common-dir 2>/dev/null || true)"
    [[ $git_dir == "$ROOT_DIR"/* ]] && git_dir=""
    # A private mount namespace: the bind mounts vanish with the command.
    unshare --mount --propagation private /bin/sh -euc '
        root=$1; tree=$2; cwd=$3; git_dir=$4; shift 4
        mkdir -p "$root$tree"
        mount --bind "$tree" "$root$tree"
        if [ -n "$git_dir" ]; then
            mkdir -p "$root$git_dir"
            mount --bind "$git_dir" "$root$git_dir"
        fi
        mount -t proc proc "$root/proc"
        mount --rbind /dev "$root/dev"
        exec chroot "$root" /bin/sh -c "cd \"\$0\" && exec \"\$@\"" "$cwd" "$@"
    ' sh "$root" "$ROOT_DIR" "$PWD" "$git_dir" env -i "${environment[@]}" "$@"
}

# Sets PYTHON_CMD (the command that runs the environment's python) and WHERE.
prepare() {
    local blender=$1 requirements version key python
    requirements="$(requirements_of "$blender")"
    version="$(python_version_of "$requirements")"
    [[ -n $version ]] || die "$requirements names no '# python: X.Y'"
    # shellcheck disable=SC2046
    key="$(key_of "$requirements" $(included_of "$requirements"))"
    python="$(host_python "$version")"
    if [[ -n $python ]]; then
        local venv="$CACHE/venv/blender-$blender-py$version-$key"
        ROOT_PREFIX="" locked "venv-$blender-$key" make_venv "$python" "$venv" "$requirements"
        PYTHON_CMD=("$venv/bin/python")
        WHERE="$venv"
    else
        local suite root venv
        suite="$(debian_suite_of "$version")"
        root="$CACHE/root/$suite-py$version-$(root_packages_of "$version" | key_of)"
        venv="/opt/cg-geometry/blender-$blender-$key"
        locked "root-$suite" make_root "$suite" "$root" "$version"
        refresh_root_files "$root"
        ROOT_PREFIX="$root" locked "venv-$blender-$key-$suite" \
            make_venv "/usr/bin/python$version" "$venv" "$requirements" in_root "$root"
        PYTHON_CMD=(in_root "$root" "$venv/bin/python")
        WHERE="chroot $root, $venv"
    fi
}

command=${1:-}
blender=${2:-}
[[ -n $command && -n $blender ]] || die "usage: tools/testenv.sh run|path|describe X.Y [ARGS...]"
shift 2
prepare "$blender"
case $command in
    run) "${PYTHON_CMD[@]}" "$@" ;;
    path)
        [[ ${#PYTHON_CMD[@]} == 1 ]] || die "Blender $blender runs in a Debian root here; use 'tools/testenv.sh run $blender'"
        echo "${PYTHON_CMD[0]}"
        ;;
    describe)
        "${PYTHON_CMD[@]}" -c "import bpy, numpy, platform; print(f'Blender {bpy.app.version_string}, Python {platform.python_version()}, numpy {numpy.__version__}')" | tr -d '\n'
        echo " ($WHERE)"
        ;;
    *) die "unknown command '$command'" ;;
esac
