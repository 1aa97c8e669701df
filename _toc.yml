# Table of contents: one chapter per group of worked examples.
format: jb-book
root: book/intro
