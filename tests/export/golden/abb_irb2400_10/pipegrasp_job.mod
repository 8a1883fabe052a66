MODULE pipegrasp_job
  ! RAPID program pipegrasp_job for abb_irb2400_10, written by pipegrasp.
  ! Joint angles in degrees; digital output doGripper1 drives the gripper: 1 closes, 0 opens.
  CONST jointtarget jt1:=[[17.896089,-35.721443,39.222851,-36.994676,49.090394,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt2:=[[17.896089,-29.991865,34.925667,-36.994676,46.225605,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt3:=[[17.896089,-24.262287,30.628484,-36.994676,43.360816,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt4:=[[20.831614,-26.115558,33.118375,-33.295208,40.170650,-45.326748],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt5:=[[23.767138,-27.968829,35.608265,-29.595741,36.980483,-40.927056],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt6:=[[26.702663,-29.822099,38.098156,-25.896273,33.790316,-36.527363],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt7:=[[29.638187,-31.675370,40.588046,-22.196805,30.600150,-32.127670],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt8:=[[29.638187,-37.404948,44.598751,-22.196805,30.600150,-32.127670],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST jointtarget jt9:=[[12.449453,-45.999315,52.047202,0.000000,30.600150,0.000000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  PROC main()
    VelSet 25,5000;
    AccSet 25,100;
    SetDO doGripper1,0;
    ! move 0: pre_grasp
    MoveAbsJ jt1,vmax,fine,tool0;
    ! move 1: approach
    MoveAbsJ jt2,vmax,fine,tool0;
    ! move 2: grasp
    MoveAbsJ jt3,vmax,fine,tool0;
    SetDO doGripper1,1;
    WaitTime 0.500;
    ! move 3: carry
    MoveAbsJ jt4,vmax,fine,tool0;
    ! move 4: carry
    MoveAbsJ jt5,vmax,fine,tool0;
    ! move 5: carry
    MoveAbsJ jt6,vmax,fine,tool0;
    ! move 6: release
    MoveAbsJ jt7,vmax,fine,tool0;
    SetDO doGripper1,0;
    WaitTime 0.500;
    ! move 7: retreat
    MoveAbsJ jt8,vmax,fine,tool0;
    ! move 8: retreat
    MoveAbsJ jt9,vmax,fine,tool0;
  ENDPROC
ENDMODULE
