// robocheck PDF report: page setup, fonts, styles and the helpers that
// report.typ.j2 calls.  Only fonts bundled with the typst package are named
// (Libertinus Serif, New Computer Modern Math, DejaVu Sans Mono), and the
// exporter compiles with system fonts ignored, so every machine gives the
// same bytes.

#let colours = (
  "PASS": rgb("#1a7f37"),
  "FAIL": rgb("#cf222e"),
  "UNDECIDED": rgb("#9a6700"),
  "undecided": rgb("#9a6700"),
  "holds": rgb("#1a7f37"),
  "does not hold": rgb("#cf222e"),
  "holds approximately": rgb("#0969da"),
)

#let report(footer: "", body) = {
  set page(
    paper: "a4",
    margin: (x: 1.8cm, top: 2cm, bottom: 2.2cm),
    footer: context {
      set text(size: 8pt, fill: luma(90))
      footer
      h(1fr)
      counter(page).display("1 / 1", both: true)
    },
  )
  set text(font: "Libertinus Serif", size: 10pt, lang: "en", hyphenate: false)
  set par(justify: false, leading: 0.6em, spacing: 0.9em)
  set math.equation(numbering: none)
  show math.equation: set text(font: "New Computer Modern Math")
  show raw: set text(font: "DejaVu Sans Mono", size: 8pt)
  set heading(numbering: none)
  show heading.where(level: 1): set text(size: 17pt)
  show heading.where(level: 2): set text(size: 13pt)
  show heading.where(level: 2): set block(above: 1.6em, below: 0.8em)
  show heading.where(level: 3): set text(size: 10.5pt)
  set table(stroke: 0.4pt + luma(190), inset: (x: 4pt, y: 3.5pt))
  show table.cell.where(y: 0): set text(weight: "bold")
  set figure(gap: 0.8em)
  body
}

// A status or verdict label in its colour.
#let badge(label) = text(fill: colours.at(label, default: luma(60)), weight: "bold", label)

// Small monospace text for ids, keys and evidence.
#let mono(body) = text(font: "DejaVu Sans Mono", size: 7.5pt, body)

// Evidence and machine text, in monospace.  sympy text such as
// "2*I1*g0**2*m2..." has no spaces to break at, so words longer than a cell
// get break opportunities (zero-width spaces) after operators and commas;
// short words are left alone so they copy out of the PDF unchanged.
#let code(s) = mono(s.split(" ").map(w => if w.len() > 24 {
  w.replace(regex("[*+,(\\[=/-]"), m => m.text + "\u{200B}")
} else { w }).join(" "))

// A display equation that never runs off the page: content wider than the
// text column is scaled down to fit (the exporter splits long matrices and
// sums into several equations first, so scaling stays moderate).
#let fitted(body) = layout(size => {
  let w = measure(body).width
  if w > size.width {
    let k = size.width / w * 100%
    scale(x: k, y: k, reflow: true, body)
  } else {
    body
  }
})

#let equation(body) = block(breakable: true, width: 100%, above: 0.6em, below: 0.9em, fitted(body))

// The heading of one quantity: its key, unit and one-line meaning.
#let quantity-head(key, unit, meaning) = block(above: 1.1em, below: 0.3em, breakable: false)[
  #mono(text(size: 8.5pt, key))#if unit != "" [ #text(size: 8.5pt, fill: luma(80))[\[#unit\]]] --- #meaning
]
