# expect: vehicles.auv.reference_via :: no vehicle 'boat'
name: broken
duration: 5.0
vehicles:
  auv:
    model: remus100
    initial: {pos: [0, 0, -20]}
    reference_via: boat
    reference: {type: line, start: [0, 0, -20], speed: 1.5}
