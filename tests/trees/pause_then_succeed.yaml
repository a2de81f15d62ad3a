name: pause_then_succeed
doc: Wait, then succeed; guarded by a timeout and a recovery.
params:
  seconds: {required: true, type: float}
root:
  recover:
    attempts: 2
    child:
      timeout:
        seconds: 5.0
        child:
          sequence:
            memory: false
            children:
              - wait: {seconds: $seconds}
              - succeed: {}
    recovery: {fail: {reason: nothing to recover with}}
