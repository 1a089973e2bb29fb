# Sourced by install_tree.sh and deb_package.sh: hidden CMD... runs CMD with the source tree
# ($src) out of sight: in a private mount namespace with an empty tmpfs over it (root, or where
# unprivileged user namespaces are allowed). Elsewhere CMD runs with the tree visible and a note
# says so. The binary under test finds nothing through its build-time paths either way.
hidden() {
  if unshare --mount --map-root-user true 2>/dev/null || unshare --mount true 2>/dev/null; then
    local flags=(--mount)
    [ "$(id -u)" -eq 0 ] || flags+=(--map-root-user)
    unshare "${flags[@]}" bash -c 'mount -t tmpfs none "$0" && [ -z "$(ls -A "$0")" ] && exec "$@"' \
      "$src" "$@"
  else
    echo "note: cannot unshare a mount namespace here; the source tree stays visible" >&2
    "$@"
  fi
}
