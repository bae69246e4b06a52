#!/usr/bin/env python3
"""Asks the planner (GridPlanner's `reach` action) to bring the arm's tracked body to pixel X Y of the left image.

    rosrun visual_collision_learning reach.py 320 200 [--max-steps 200] [--timeout 300] [--ns /]

Prints the feedback as the arm moves and the result; exits 0 when the target was reached, 1 when the goal failed
(with the planner's reason), 2 when no planner answered. Ctrl-C cancels the goal.
"""
import argparse
import sys

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from visual_collision_learning.msg import ReachAction, ReachGoal


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('x', type=float, help='target column [px] in the left image')
    parser.add_argument('y', type=float, help='target row [px] in the left image')
    parser.add_argument('--max-steps', type=int, default=0, help="commands at most (0: the planner's default)")
    parser.add_argument('--timeout', type=float, default=300.0, help='give up (and cancel) after this long [s]')
    parser.add_argument('--ns', default='', help='namespace of the reach action (the launch namespace)')
    args = parser.parse_args(rospy.myargv()[1:])
    if args.max_steps < 0:
        parser.error('--max-steps must be >= 0')
    rospy.init_node('reach_client', anonymous=True)
    name = (args.ns.rstrip('/') + '/reach') if args.ns else 'reach'
    client = actionlib.SimpleActionClient(name, ReachAction)
    if not client.wait_for_server(rospy.Duration(10.0)):
        print('no %s action server within 10 s: is launch/reach.launch (or experiment.launch) running?' % name,
              file=sys.stderr)
        return 2

    def feedback(f):
        print('step %3d: body at (%.1f, %.1f) px, V = %.3f' % (f.step, f.position.x, f.position.y, f.value))

    goal = ReachGoal()
    goal.target.x, goal.target.y = args.x, args.y
    goal.max_steps = args.max_steps
    client.send_goal(goal, feedback_cb=feedback)
    try:
        finished = client.wait_for_result(rospy.Duration(args.timeout))
    except rospy.ROSInterruptException:
        finished = False
    if not finished:
        client.cancel_goal()
        print('no result within %.0f s: goal cancelled' % args.timeout, file=sys.stderr)
        return 1
    r = client.get_result()
    state = client.get_state()
    if r is None:
        print('the goal ended without a result (state %d)' % state, file=sys.stderr)
        return 1
    if r.success and state == GoalStatus.SUCCEEDED:
        print('reached (%.1f, %.1f) px in %d steps (shortest grid path %d), %d blocked' %
              (args.x, args.y, r.steps, r.shortest_steps, r.blocked))
        return 0
    print('not reached after %d steps: %s' % (r.steps, r.reason), file=sys.stderr)
    return 1


if __name__ == '__main__':
    sys.exit(main())
