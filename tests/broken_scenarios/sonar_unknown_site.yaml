# expect: vehicles.usv1.sonar.site :: no site 'bow'
name: broken
duration: 5
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}, sonar: {site: bow}}
