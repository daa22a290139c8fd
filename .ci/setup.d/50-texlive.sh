# pdflatex for the report test that compiles report.tex (tests/report.rs): the
# LaTeX base (pdflatex, article, graphicx) and booktabs (texlive-latex-recommended).
# No recommends: no documentation, no extra fonts (~16 packages).
if [ "$(id -u)" = 0 ]; then
    ci_apt_install texlive-latex-base texlive-latex-recommended
fi
if command -v pdflatex >/dev/null 2>&1; then
    export PDFLATEX="$(command -v pdflatex)"
fi
