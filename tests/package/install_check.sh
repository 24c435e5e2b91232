#!/usr/bin/env bash
# Installs a mocapbox .deb into a clean root of its Debian release, as apt would on a board, and
# checks it there: apt found every dependency in that release, the maintainer scripts made the
# service's user and enabled its unit, the files landed where the unit and the tools expect them,
# the unit may bind port 80, the first-boot password file becomes the password file, and `mocap
# --help` and `mocapbox --help` run from the installed root.
#
#   install_check.sh DEB RELEASE ARCH       RELEASE: bookworm or trixie; ARCH: amd64 or arm64
#
# The root is `mmdebstrap --variant=apt` (essential packages and apt) with systemd, and the .deb
# is installed there with `apt-get install ./DEB`. A foreign ARCH (arm64 here) runs its
# maintainer scripts through qemu-user-static's binfmt_misc entry (scripts/setup --binfmt sets it
# up). Needs root. Exit 0 when every check passes; prints each failed check and exits 1 otherwise.
set -uo pipefail

deb=$(realpath "${1:?usage: install_check.sh DEB RELEASE ARCH}")
release=${2:?usage: install_check.sh DEB RELEASE ARCH}
arch=${3:?usage: install_check.sh DEB RELEASE ARCH}

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }
check() { local what=$1; shift; if "$@"; then pass "${what}"; else fail "${what}"; fi; }

work=$(mktemp -d "${TMPDIR:-/var/tmp}/mocapbox-install.XXXXXX")
trap 'rm -rf --one-file-system "${work}"' EXIT
root=${work}/root
echo "install_check: ${deb##*/} into a clean ${release} ${arch} root (${root})"
# As a user would: `apt install ./mocapbox_....deb` on the release's clean system.
name=${deb##*/}
if ! mmdebstrap --quiet --variant=apt --arch="${arch}" --include=systemd \
  --customize-hook="copy-in ${deb} /tmp" \
  --customize-hook="chroot \"\$1\" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends /tmp/${name}" \
  "${release}" "${root}" >"${work}/mmdebstrap.log" 2>&1; then
  grep -v '^Get:\|^Selecting\|^Preparing\|^Unpacking\|^Setting up' "${work}/mmdebstrap.log" | tail -n 30
  echo "FAIL: apt could not install ${name} into a clean ${release} ${arch} root (above)"
  exit 1
fi
in_root() { chroot "${root}" "$@"; }

check "dpkg has mocapbox installed" test "$(in_root dpkg-query -W -f='${Status}' mocapbox)" = "install ok installed"
echo "Depends: $(in_root dpkg-query -W -f='${Depends}' mocapbox)"
for f in /usr/bin/mocapbox /usr/bin/mocap; do
  check "${f} is executable" test -x "${root}${f}"
done
check "the unit is in /usr/lib/systemd/system or /lib/systemd/system" \
  sh -c "test -f '${root}/usr/lib/systemd/system/mocapbox.service' || test -f '${root}/lib/systemd/system/mocapbox.service'"
check "the unit is enabled at boot (multi-user.target.wants)" \
  test -L "${root}/etc/systemd/system/multi-user.target.wants/mocapbox.service"
check "the config /etc/mocapbox/mocapbox.conf" test -s "${root}/etc/mocapbox/mocapbox.conf"
check "the pose networks match their SHA256SUMS" \
  sh -c "cd '${root}/usr/share/mocapbox/models' && sha256sum --quiet -c SHA256SUMS"
check "the service user mocapbox exists" sh -c "chroot '${root}' getent passwd mocapbox >/dev/null"
groups=$(in_root id -nG mocapbox 2>/dev/null)
in_groups() { [[ " ${groups} " == *" video "* && " ${groups} " == *" gpio "* ]]; }
check "mocapbox is in the video and gpio groups (${groups})" in_groups
check "the takes folder's home /var/lib/mocapbox" test -d "${root}/var/lib/mocapbox"
check "/var/lib/mocapbox (takes, web password) is owned by mocapbox" \
  test "$(in_root stat -c %U /var/lib/mocapbox)" = mocapbox
unit_file=$(ls "${root}"/usr/lib/systemd/system/mocapbox.service "${root}"/lib/systemd/system/mocapbox.service 2>/dev/null | head -n 1)
check "the unit may bind port 80 (AmbientCapabilities=CAP_NET_BIND_SERVICE)" \
  grep -qx 'AmbientCapabilities=CAP_NET_BIND_SERVICE' "${unit_file}"
check "the unit turns a first-boot password file into the password file, as root, never failing" \
  grep -qx 'ExecStartPre=-+/usr/bin/mocapbox --config /etc/mocapbox/mocapbox.conf --first-boot-password' "${unit_file}"
check "the phone pages are in /usr/share/mocapbox/web" test -s "${root}/usr/share/mocapbox/web/index.html"
check "the default config has the web server's keys" grep -q '"first_boot_password_file"' "${root}/etc/mocapbox/mocapbox.conf"
# The first boot without a screen, as the unit's ExecStartPre runs it (root): the clear file on the
# boot partition becomes the mocapbox user's password file, and is gone.
mkdir -p "${root}/boot/firmware"
echo "installed box" >"${root}/boot/firmware/mocapbox-password.txt"
in_root mocapbox --config /etc/mocapbox/mocapbox.conf --first-boot-password >"${work}/first-boot.log" 2>&1
first_boot_ok() {
  test ! -e "${root}/boot/firmware/mocapbox-password.txt" &&
    test "$(in_root stat -c '%U %a' /var/lib/mocapbox/web-password)" = "mocapbox 600" &&
    grep -q '^\$argon2id\$' "${root}/var/lib/mocapbox/web-password"
}
check "the first-boot password file is hashed into /var/lib/mocapbox/web-password (mocapbox, 0600) and removed ($(cat "${work}/first-boot.log"))" first_boot_ok
check "mocap --help runs in the installed root" sh -c "chroot '${root}' mocap --help >/dev/null"
check "mocapbox --help runs in the installed root" sh -c "chroot '${root}' mocapbox --help >/dev/null"

if ((failures)); then
  echo "install_check: ${failures} check(s) failed"
  exit 1
fi
echo "install_check: all checks passed (${release} ${arch})"
