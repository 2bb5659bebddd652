"""Reports: summary tables, text, figures and documents.

:mod:`wptskin.report.tables` and :mod:`wptskin.report.text` (the text and JSON-ready data
the command line prints) need nothing beyond numpy and pint; the figure modules
(``*_figure``, ``*_figures``) are the package's only users of matplotlib and are
imported only when a figure is drawn. Every figure function draws a new figure, or into
the axes (``ax=``) or figure (``fig=``) it is given;
:func:`wptskin.report.figure_files.save_figure` writes one.
"""
