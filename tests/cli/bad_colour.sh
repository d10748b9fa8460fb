#!/usr/bin/env bash
# Colour-management flags on render and still (docs/colour.md): an unknown
# --view or --look, a missing --ocio-config or $OCIO exit 2 naming what the
# config offers and write nothing; a studio config named by $OCIO or
# --ocio-config is used, with its own default view when --view is not given.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" in
good=$scratch/in/good.toml
write_clip_scene "$good" 4 "48, 27" 1

out=(--out "$work/x/frame.####.png" --frames 1 --quiet)
expect_bad '--view: view "log" is not in' "$bin" render "$good" "${out[@]}" --view log
expect_bad 'has "standard", "filmic")' "$bin" render "$good" "${out[@]}" --view log
expect_bad '--look: look "sepia" is not in' "$bin" render "$good" "${out[@]}" --look sepia
expect_bad '(it has "plus one stop")' "$bin" still "$good" --out "$work/s.png" --look sepia
expect_bad "--ocio-config: no such config file '$scratch/none.ocio'" \
  "$bin" render "$good" "${out[@]}" --ocio-config "$scratch/none.ocio"
expect_bad "OCIO: no such config file '$scratch/none.ocio'" \
  env OCIO="$scratch/none.ocio" "$bin" render "$good" "${out[@]}"
printf 'not: [a config\n' >"$scratch/in/broken.ocio"
expect_bad "--ocio-config: OpenColorIO config $scratch/in/broken.ocio:" \
  "$bin" render "$good" "${out[@]}" --ocio-config "$scratch/in/broken.ocio"

# A studio config: one display whose default view is a plain gamma 2.2 and a
# second view "Raw". $OCIO selects it; its default view applies (not the
# scene's "standard", which it does not have); --view picks from its views.
studio=$scratch/in/studio.ocio
cat >"$studio" <<'OCIO'
ocio_profile_version: 2
roles:
  default: lin
  scene_linear: lin
file_rules:
  - !<Rule> {name: Default, colorspace: default}
displays:
  Studio Monitor:
    - !<View> {name: Gamma 2.2, colorspace: g22}
    - !<View> {name: Raw, colorspace: lin}
colorspaces:
  - !<ColorSpace> {name: lin}
  - !<ColorSpace>
    name: g22
    from_scene_reference: !<ExponentTransform> {value: 2.2, direction: inverse}
OCIO
expect_bad 'has "Gamma 2.2", "Raw")' env OCIO="$studio" "$bin" render "$good" "${out[@]}" --view filmic
render_to() {  # render_to FILE ARGS...: frame 1 as a PNG
  local file=$1
  shift
  "$bin" render "$good" --out "${file%.png}.#.png" --frames 1 --quiet "$@" ||
    fail "render $* failed"
}
mkdir -p "$work"
render_to "$work/std.png" --view standard
render_to "$work/filmic.png" --view filmic
OCIO="$studio" render_to "$work/studio.png"
render_to "$work/studio_flag.png" --ocio-config "$studio"
OCIO="$scratch/none.ocio" render_to "$work/studio_over_env.png" --ocio-config "$studio"
render_to "$work/raw.png" --ocio-config "$studio" --view Raw
cmp -s "$work/std.1.png" "$work/filmic.1.png" && fail "--view filmic wrote the same bytes as standard"
cmp -s "$work/std.1.png" "$work/studio.1.png" && fail "\$OCIO's studio config was not used"
cmp -s "$work/studio.1.png" "$work/studio_flag.1.png" || fail "--ocio-config and \$OCIO differ"
cmp -s "$work/studio.1.png" "$work/studio_over_env.1.png" || fail "--ocio-config did not win over \$OCIO"
cmp -s "$work/studio.1.png" "$work/raw.1.png" && fail "--view Raw changed nothing"
# With the project's own config named explicitly, filmic goes through OCIO
# the same way as the built-in choice.
render_to "$work/filmic_env.png" --ocio-config "$src/share/ocio/config.ocio" --view filmic
cmp -s "$work/filmic.1.png" "$work/filmic_env.1.png" || fail "the project config by path gives other filmic bytes"
finish bad_colour
