# Fragment: copy the fetched upstream sources (assets of algorithms.yaml `images:`, put into the
# build context at their `into` path under src/) and apply this image's patches.
# Layout: patches/<S>/NNNN-what.patch applies to src/<S> (the source whose `into` is src/<S>),
# in file-name order, with `patch -p1 --forward --fuzz=0`: a patch that does not apply exactly
# fails the build and names itself. Each patch file starts with a header (plain text before the
# first `---`/`diff` line, which patch ignores) saying what it fixes and why.
# The build context always holds a patches/ folder (evalctl adds it, empty when the image has no
# patch), so this COPY works for an image without patches too.
COPY src/ /build/src/
COPY patches/ /build/patches/
RUN set -eu; cd /build; \
    for d in patches/*/; do \
      [ -d "$d" ] || continue; s="$(basename "$d")"; \
      [ -d "src/$s" ] || { echo "evalctl: patches/$s has no source src/$s" >&2; exit 1; }; \
      for p in "$d"*.patch; do \
        [ -e "$p" ] || continue; \
        echo "evalctl: applying $p to src/$s"; \
        patch -d "src/$s" -p1 --forward --fuzz=0 --batch --no-backup-if-mismatch < "$p" \
          || { echo "evalctl: patch $p does not apply to src/$s: fix or remove it" >&2; exit 1; }; \
      done; \
    done
