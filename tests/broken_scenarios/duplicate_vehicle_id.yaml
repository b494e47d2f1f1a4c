# expect: line 6 :: key 'usv1' is given twice (lines 5 and 6)
name: broken
duration: 5
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}}
  usv1: {model: remus100, initial: {pos: [0, 0, -5]}}
