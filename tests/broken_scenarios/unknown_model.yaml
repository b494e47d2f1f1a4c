# expect: vehicles.usv1.model :: unknown model 'catamaran'
name: broken
duration: 5
vehicles:
  usv1: {model: catamaran}
