tree: commands
description: >
  Turn an understood intent into an action, filling in "spot" from the pointing gesture
  (multimodal fusion, paper 5.3.3 and 5.8).
root:
  selector:
    name: handle command
    memory: false
    children:
      - sequence:
          name: nothing to do
          memory: false
          children:
            - condition: "intent_pending == null"
      - sequence:
          name: needs a spot
          memory: true
          children:
            - condition: "intent_pending.entities.position == 'spot'"
            - timeout:
                after: 3s
                child:
                  wait_until: "spot != null and since(spot.timestamp) < 2"
            - do:
                - publish:
                    topic: cube_action
                    message:
                      source: {letter: "=intent_pending.entities.letter",
                               color: "=intent_pending.entities.color"}
                      destination: {position: "=[spot.cell[0], spot.cell[1], 1]"}
                - say: "OK"
                - set: {intent_pending: null}
                - raise: command_sent
      - do:
          - say: "Sorry, I can only move cubes to where you point for now."
          - set: {intent_pending: null}
          - raise: command_refused
