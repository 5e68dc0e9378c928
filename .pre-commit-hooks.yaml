# pre-commit hooks shipped by smartloc (https://pre-commit.com); see docs/verification.md.
- id: smartloc-verify
  name: smartloc verify (behaviour nets)
  description: Check the properties declared in smartloc behaviour net files; fails with a counterexample, or when a net declares no properties.
  entry: smartloc verify --require-properties
  language: python
  files: (^|/)nets/[^/]+\.(ya?ml|pnml)$
  require_serial: false
