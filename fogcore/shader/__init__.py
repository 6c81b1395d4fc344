"""Shaders for a fog design, in two layers: a language-neutral description and one emitter per language.

* :mod:`fogcore.shader.description`: :class:`~fogcore.shader.description.ShaderDescription`, what
  a design's shader holds, with no language in it: which code families and how many terms of
  each, the signatures of per-term codes (the polynomials' degrees and tiling), the uniform
  layout (arrays of vec4 rows plus the globals), the loop bounds, the packed float64 values at
  time t relative to an origin (:meth:`~fogcore.shader.description.ShaderDescription.frame`),
  and per term its unmoved rows, wind factor and shift rules
  (:meth:`~fogcore.shader.description.ShaderDescription.terms`). What each family packs and the
  names of its templates are in its registry record (``fogcore.families``, ``Family.shader``,
  :mod:`fogcore.families.shader`).
* :mod:`fogcore.shader.glsl`: the GLSL 330 emitter the renderer uses (:class:`~fogcore.shader.glsl.FogShader`),
  templates in ``templates/glsl/``: values as uniforms, so an edit never recompiles.

**Adding an emitter** (HLSL, WGSL, Godot, ...) is one module here plus its templates in
``templates/<language>/``, one per template name the family records give
(``CodeFamily.templates_of(signature)``: ``cosine``, ``line``, ``segment``, ``poly1_common``,
``polyn_periodic``, ...) and a library template of its own. It reads a description and never a
family's fields:

1. ``d = ShaderDescription.from_design(design)``; walk ``d.codes`` (a ``CodeUse`` per code family,
   in the order of the sum; ``use.slots`` gives each term's index, signature, first row and row
   count) and render each code's templates; a code with ``per_term`` (polynomials) gets one
   block per slot, written by a function of the emitter (see ``glsl._poly_code``: Horner
   expressions, quadrature nodes from :func:`fogcore.families.polynomial.quadrature_nodes`).
2. Values, either way:
   * as uniforms, like the GLSL emitter: ``d.frame(design, t, sun, origin=eye).arrays[array]``
     is the (rows, 4) float64 block of each array, already moved by the wind and made relative
     to the eye (``FrameValues`` also holds the globals, see ``description.GLOBALS``);
   * baked as constants with time inside the exported function (D(t) of the wind's keys and
     the tracks evaluated in the shader): ``d.terms(design, t)`` gives per term its slot, its
     ``rows`` unmoved (world origin, no wind), its ``wind`` factor and its ``shifts``
     (:class:`fogcore.families.shader.Shift`: ``point`` xyz += d, ``y`` y += d.y, ``plane``
     w += sign dot(xyz, d) reduced modulo its period), to apply in the shader with
     d = wind * D(t) - eye before the family code runs on eye-relative points (D(t) is the
     integral of ``design.wind``'s velocity keys, piecewise quadratic in t:
     :meth:`fogcore.wind.Wind.displacement` is the float64 truth to test it against). A track that
     animates a term's field changes its rows: sample ``d.terms`` at the track's keys, or
     rebuild the rows from ``family.shader.rows(term)`` per key.
3. The row layout of every family is written once, in its record's ``rows`` docstrings and
   comments; the templates read the same rows in every language.

A test per emitter compiles its output in that language's own compiler (issue 8).
"""
