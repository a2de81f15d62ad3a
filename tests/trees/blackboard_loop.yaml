name: blackboard_loop
doc: Write a list, then visit each item, retrying a check and waiting in simulated time.
params:
  expected: {default: 2, type: int, doc: the item the check looks for}
  pause: {default: 0.5, type: float}
root:
  sequence:
    children:
      - set: {key: items, value: [1, 2, 3]}
      - for_each:
          items: "{items}"
          as: item
          child:
            fallback:
              children:
                - retry:
                    attempts: 2
                    child: {check: {value: "{item}", equals: $expected}}
                - wait: {name: pause, seconds: $pause}
      - subtree: {tree: pause_then_succeed, with: {seconds: $pause}}
