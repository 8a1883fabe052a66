MODULE pipegrasp_job_a33fa4
  ! RAPID program pipegrasp_job_a33fa4 for abb_irb2400_10, written by pipegrasp 9.8.7
  ! order pipegrasp-job, input hash 0123456789abcdef0123456789abcdef
  ! Entry routine pipegrasp_job_a33fa4_run. Joint angles in degrees; digital output doGripper1 drives the gripper: 1 closes, 0 opens.
  ! tGripper: the TCP and the gripper's load on the flange; loadPipe: the pipe held from grasp to
  ! release, centre of gravity in the tool frame (point masses: inertia not modelled); wobjCell:
  ! the cell's world frame in the robot's base frame.
  LOCAL PERS tooldata tGripper:=[TRUE,[[0.000,0.000,165.000],[1.000000000,0.000000000,0.000000000,0.000000000]],[1.500,[0.000,0.000,55.000],[1,0,0,0],0,0,0]];
  LOCAL PERS loaddata loadPipe:=[0.750,[10.000,-20.000,30.000],[1,0,0,0],0,0,0];
  LOCAL PERS wobjdata wobjCell:=[FALSE,TRUE,"",[[0.000,0.000,0.000],[0.000000000,-1.000000000,0.000000000,0.000000000]],[[0,0,0],[1,0,0,0]]];
  LOCAL CONST jointtarget jt1:=[[11.459156,-40.107046,45.836624,-28.647890,51.566202,-34.377468],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt2:=[[17.896089,-35.721443,39.222851,-36.994676,49.090394,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt3:=[[17.896089,-29.991865,34.925667,-36.994676,46.225605,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt4:=[[17.896089,-24.262287,30.628484,-36.994676,43.360816,-49.726441],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt5:=[[20.831614,-26.115558,33.118375,-33.295208,40.170650,-45.326748],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt6:=[[23.767138,-27.968829,35.608265,-29.595741,36.980483,-40.927056],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt7:=[[26.702663,-29.822099,38.098156,-25.896273,33.790316,-36.527363],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt8:=[[29.638187,-31.675370,40.588046,-22.196805,30.600150,-32.127670],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt9:=[[29.638187,-37.404948,44.598751,-22.196805,30.600150,-32.127670],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt10:=[[12.449453,-45.999315,52.047202,0.000000,30.600150,0.000000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  LOCAL CONST jointtarget jt11:=[[11.459156,-40.107046,45.836624,-28.647890,51.566202,-34.377468],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  PROC pipegrasp_job_a33fa4_run()
    VelSet 25,5000;
    AccSet 25,100;
    GripLoad load0;
    SetDO doGripper1,0;
    ! move 0: home
    MoveAbsJ jt1,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 1: pre_grasp
    MoveAbsJ jt2,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 2: approach
    MoveAbsJ jt3,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 3: grasp
    MoveAbsJ jt4,vmax,fine,tGripper\WObj:=wobjCell;
    SetDO doGripper1,1;
    WaitTime 0.500;
    GripLoad loadPipe;
    ! move 4: carry
    MoveAbsJ jt5,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 5: carry
    MoveAbsJ jt6,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 6: carry
    MoveAbsJ jt7,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 7: release
    MoveAbsJ jt8,vmax,fine,tGripper\WObj:=wobjCell;
    SetDO doGripper1,0;
    WaitTime 0.500;
    GripLoad load0;
    ! move 8: retreat
    MoveAbsJ jt9,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 9: retreat
    MoveAbsJ jt10,vmax,fine,tGripper\WObj:=wobjCell;
    ! move 10: home
    MoveAbsJ jt11,vmax,fine,tGripper\WObj:=wobjCell;
  ENDPROC
ENDMODULE
