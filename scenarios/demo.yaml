scenario: demo — a known user signs in and moves a cube by voice and pointing
description: >
  Alice walks up, is recognised, says the wake word and "put the black A there" while
  pointing at cell (10, 6); the engine fills "spot" from the pointing gesture and sends a
  CubeAction; the cube logic checks it and the arm moves the cube (in MuJoCo). Then
  she looks away for good and is signed out.
duration: 20s
steps:
  - {at: 0.5s, every: 0.2s, until: 14s, topic: attention,
     message: {person_id: 1, score: 0.92, attentive: true}}
  - {at: 1.2s, topic: face,
     message: {box: [300, 120, 380, 210], landmarks: [[320, 150], [360, 150], [340, 170], [325, 190], [355, 190]],
               identity: 7, name: Alice}}
  - {at: 3.0s, topic: wake_word, message: {text: "hey rosa"}}
  - {at: 3.6s, topic: utterance, message: {text: "put the black", final: false}}
  - {at: 4.2s, topic: utterance, message: {text: "put the black A there", confidence: 0.9}}
  - {at: 4.3s, topic: intent,
     message: {name: pick_place, text: "put the black A there", confidence: 0.9,
               entities: {letter: A, color: black, position: spot}}}
  - {at: 4.6s, topic: spot, message: {point: [0.26, 0.16, 0.0], cell: [10, 6], dwell: 1.0}}
expect:
  - {at: 2s, state: {session: signed_in.ready}, blackboard: {user_name: Alice}}
  - {at: 3.3s, state: {session: signed_in.listening}}
  - at: 5s
    state: {session: signed_in.executing}
    published:
      topic: cube_action
      match:
        source: {letter: A, color: black, position: null}
        destination: {letter: null, color: null, position: [10.0, 6.0, 1.0]}
  - at: 13s
    state: {session: signed_in.ready}
    expr: "cube_position('A', 'black') == [10, 6, 1] and max_cube_error_mm() < 5"
  - published: {topic: say, match: {text: "Hello Alice"}}
  - state: {session: idle}
  - entered: {session: [idle, identifying, signed_in.ready, signed_in.listening, signed_in.understood, signed_in.executing, signed_in.ready, idle]}
