"""Figure.from_matplotlib: SVG text that does not depend on what was drawn before."""


def _labelled_svg():
    from robocheck.analyses.core.result import Figure, pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(2.0, 1.5))
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel(r"residual $\|r\|$ [N m]")
    ax.set_ylabel(r"$\tau_c$ (dashed)")
    return Figure.from_matplotlib(fig, "f", "", "").svg


def test_mathtext_is_parsed_once_per_process_and_the_svg_is_unchanged(monkeypatch):
    """matplotlib keys its mathtext cache on the parser object, and every SVG render makes
    a new one; robocheck's cache is keyed on the parse's arguments, so a second figure
    with the same labels parses nothing, and its SVG is the same text."""
    import matplotlib._mathtext as mathtext

    first = _labelled_svg()
    parses = []
    original = mathtext.Parser.parse

    def counting(self, s, *args, **kwargs):
        parses.append(s)
        return original(self, s, *args, **kwargs)

    monkeypatch.setattr(mathtext.Parser, "parse", counting)
    second = _labelled_svg()
    assert parses == []
    assert second == first
    assert first.count("<path") > 10  # the labels' glyphs are drawn as paths


def test_a_forked_worker_lays_out_mathtext_with_its_own_fonts():
    """A parse holds the FT2Font objects it used.  A worker forked after the parent
    parsed a label must not reuse them: parent and child would read the font file
    through one shared file offset, and a glyph loaded while the other process seeks
    fails with "FT_Load_Glyph ... invalid outline" (seen on CI with the report's
    process pool).  So the child's parse of the same label uses other font objects."""
    import multiprocessing

    from matplotlib.mathtext import MathTextParser

    from robocheck.analyses.core.result import pyplot

    pyplot()
    label = r"$\|r\|_{\mathrm{mild}} \geq \tau_c$"
    parent = MathTextParser("path").parse(label)
    parent_fonts = {id(glyph[0]) for glyph in parent.glyphs}
    assert parent_fonts  # kept alive here, so an id in the child cannot be a reused address
    with multiprocessing.get_context("fork").Pool(1) as pool:
        child_fonts = pool.apply(_font_ids, (label,))
    assert child_fonts and not child_fonts & parent_fonts
    assert MathTextParser("path").parse(label) is parent  # the parent keeps its cache


def _font_ids(label):
    from matplotlib.mathtext import MathTextParser

    return {id(glyph[0]) for glyph in MathTextParser("path").parse(label).glyphs}
