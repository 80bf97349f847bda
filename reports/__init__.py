"""Turning a Result into files: HTML, PDF (Typst), JSON, Markdown.

Reports never compute science; they only render what a Result holds.
"""
