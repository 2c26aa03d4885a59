// Decodes a black-box log file the way lcm-spy decodes a channel: lcm.spy.LCMTypeDatabase finds
// the LCM types on the class path (lcm.jar and cosmik_lcmtypes.jar, as tools/cosmik-spy passes
// them), each event's fingerprint picks its class, and the class's DataInput constructor decodes
// it. Reads the file with lcm.logging.Log, as lcm-logplayer's Java twin does. Prints key=value
// lines for black_box_spy_decode_test.cpp; exits non-zero when an event does not decode.
//   java -cp lcm.jar:cosmik_lcmtypes.jar BlackBoxSpyDecode.java FILE
import java.io.ByteArrayInputStream;
import java.io.DataInput;
import java.io.DataInputStream;
import java.io.EOFException;

import lcm.lcm.LCMDataInputStream;
import lcm.logging.Log;
import lcm.spy.LCMTypeDatabase;

public class BlackBoxSpyDecode {
  public static void main(String[] args) throws Exception {
    Log log = new Log(args[0], "r");
    LCMTypeDatabase types = new LCMTypeDatabase();
    long events = 0;
    long decoded = 0;
    long timeMismatches = 0;
    String channels = "";
    String typeName = "";
    cosmik.black_box_cycle_t first = null;
    cosmik.black_box_cycle_t last = null;
    while (true) {
      Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException end) {
        break;
      }
      ++events;
      if (!channels.contains(e.channel)) channels += (channels.isEmpty() ? "" : ",") + e.channel;
      long fingerprint = new DataInputStream(new ByteArrayInputStream(e.data)).readLong();
      Class<?> cls = types.getClassByFingerprint(fingerprint);
      if (cls == null) {
        System.out.printf("error=event %d: no type on the class path has fingerprint %016x%n", e.eventNumber, fingerprint);
        System.exit(1);
      }
      Object o = cls.getConstructor(DataInput.class).newInstance(new LCMDataInputStream(e.data));
      typeName = cls.getName();
      cosmik.black_box_cycle_t m = (cosmik.black_box_cycle_t) o;
      if (m.utime != e.utime) ++timeMismatches;
      if (first == null) first = m;
      last = m;
      ++decoded;
    }
    log.close();
    System.out.println("events=" + events);
    System.out.println("decoded=" + decoded);
    System.out.println("channels=" + channels);
    System.out.println("type=" + typeName);
    System.out.println("time_mismatches=" + timeMismatches);
    if (first != null) {
      System.out.println("first_cycle=" + first.cycle);
      System.out.println("last_cycle=" + last.cycle);
      System.out.println("first_n_joints=" + first.n_joints);
      System.out.println("first_q_rad_3=" + Double.toString(first.q_rad[3]));
      System.out.println("last_fault_flags=" + last.fault_flags);
      System.out.println("last_separation_m=" + Double.toString(last.separation_m));
    }
  }
}
