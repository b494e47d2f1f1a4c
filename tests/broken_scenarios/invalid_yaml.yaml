# expect: line :: not valid YAML
name: broken
vehicles: [unclosed
