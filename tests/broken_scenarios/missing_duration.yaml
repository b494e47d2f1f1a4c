# expect: duration :: required key is missing
name: broken
vehicles:
  usv1: {model: usv}
