# expect: duration :: valid number
name: broken
duration: long
vehicles:
  usv1: {model: usv}
