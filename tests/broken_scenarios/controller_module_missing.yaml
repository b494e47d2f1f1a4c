# expect: controller_modules.0 :: cannot import
name: broken
duration: 5
controller_modules: [no_such_package.laws]
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}}
