# Fragment (last step of a build stage): which Debian packages the built programs need at run
# time, exactly. For every ELF file under $EVALCTL_INSTALL, the libraries it links directly
# (readelf NEEDED) are resolved to files by ldd (with $EVALCTL_INSTALL/lib on the path for the
# image's own libraries, whose own NEEDED are read in turn; a build-tree RPATH may resolve them
# elsewhere: a name present in $EVALCTL_INSTALL/lib is the image's own); every other file is mapped to the package that ships it (dpkg -S, trying the path as ldd prints it, resolved,
# and with and without the /usr prefix: Debian 12 is merged-/usr and dpkg records one
# spelling). The sorted list goes to $EVALCTL_INSTALL/runtime-packages.txt, which the runtime
# stage installs (apt adds their dependencies), and nothing else besides python3. A library that
# is not found, or that no package ships, fails the build here, naming it.
RUN set -eu; cd "$EVALCTL_INSTALL"; : > /tmp/evalctl-libs; \
    for f in $(find . -type f); do \
      head -c 4 "$f" | grep -q 'ELF' || continue; \
      LD_LIBRARY_PATH="$EVALCTL_INSTALL/lib" ldd "$f" > /tmp/evalctl-ldd 2>&1 || continue; \
      if grep 'not found' /tmp/evalctl-ldd; then echo "evalctl: $f: a shared library is not found (above)" >&2; exit 1; fi; \
      readelf -d "$f" | sed -n 's/.*(NEEDED).*\[\(.*\)\].*/\1/p' > /tmp/evalctl-needed; \
      awk 'NR == FNR {need[$1] = 1; next} $2 == "=>" && ($1 in need) && $3 ~ /^\// {print $3}' \
        /tmp/evalctl-needed /tmp/evalctl-ldd >> /tmp/evalctl-libs; \
    done; \
    : > runtime-packages.txt; \
    for l in $(sort -u /tmp/evalctl-libs); do \
      case "$l" in "$EVALCTL_INSTALL"/*) continue;; esac; \
      [ ! -e "$EVALCTL_INSTALL/lib/$(basename "$l")" ] || continue; \
      p=""; \
      for c in "$l" "$(readlink -f "$l")" "${l#/usr}" "/usr$l"; do \
        p="$(dpkg -S "$c" 2>/dev/null | head -n1 | cut -d: -f1)"; [ -z "$p" ] || break; \
      done; \
      [ -n "$p" ] || { echo "evalctl: no Debian package ships $l" >&2; exit 1; }; \
      echo "$p" >> runtime-packages.txt; \
    done; \
    sort -u -o runtime-packages.txt runtime-packages.txt; \
    echo "evalctl: runtime packages:"; cat runtime-packages.txt; \
    rm -f /tmp/evalctl-libs /tmp/evalctl-ldd /tmp/evalctl-needed
